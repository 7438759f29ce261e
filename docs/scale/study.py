"""A robust design study of a million candidates on a Dask cluster (docs/scale.md).

    python3 docs/scale/study.py                           # a local cluster of 2 workers
    python3 docs/scale/study.py tcp://scheduler:8786      # a running cluster

180° in a 12 mm lumen, 4 to 10 notches, every finalist checked against ±0.01 mm cut
tolerances (200 Monte Carlo parts), in 32 shards of their own seed.
"""

import sys
import time

from dask.distributed import Client, LocalCluster

import sidenotch


def main():
    if len(sys.argv) > 1:
        client = Client(sys.argv[1])
        cluster = None
    else:
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
    workers = len(client.scheduler_info()["workers"])
    t = time.time()
    study = sidenotch.design_study(
        target_deg=180,
        lumen_mm=12,
        candidates=1_000_000,
        shards=32,
        executor=client,
        tolerance_mm=0.01,
        yield_samples=200,
    )
    seconds = time.time() - t
    ok = [s for s in study.shards if s.get("ok")]
    best = study.best
    s = best.summary
    print(f"{study.candidates} candidates in {len(study.shards)} shards on {workers} workers: {seconds:.0f} s ({study.candidates / seconds:.0f}/s)")
    print(f"verified designs: {len(ok)} of {len(study.shards)} shards")
    for r in study.shards:
        if not r.get("ok"):
            print(f"  shard of seed {r['seed']}: {r.get('error', 'its design failed verification')[:160]}")
    print(f"best: seed {min(ok, key=lambda r: r['objective'])['seed']}, {len(best.instrument)} notches, "
          f"{s['objectives']['force_n']:.4f} N to 180°, length {s['objectives']['length_mm']:.2f} mm, "
          f"yield {s['yield']['passed']}/{s['yield']['samples']} parts within ±{s['yield']['tolerance_mm']} mm")
    forces = sorted(r["objective"] for r in ok)
    print(f"force over the shards' designs: {forces[0]:.4f} … {forces[-1]:.4f} N")
    with open("design.toml", "w") as f:
        f.write(best.config_toml)
    print("wrote design.toml")
    client.close()
    if cluster is not None:
        cluster.close()


if __name__ == "__main__":
    main()
