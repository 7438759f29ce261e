"""Make docs/python/deep-notch.csv: sample 1 with notch 3 cut 0.08 mm deeper, loaded to
1.6 N and unloaded, three trials, tooth corners with 0.03 mm and Θ with 0.5° of noise.

    python3 docs/python/make-data.py     (from the repository's root)
"""

import pathlib

import numpy as np
import pandas as pd

import sidenotch

here = pathlib.Path(__file__).resolve().parent
import sys

sys.path.insert(0, str(here))
import deep_notch  # noqa: E402,F401  (registers the effect)

base = sidenotch.Instrument.sample("sample-1")
truth = sidenotch.Instrument.from_toml_str(base.to_toml() + "\n[effects.deep_notch]\ndg_mm = 0.08\n", name="truth.toml")
rng = np.random.default_rng(2026)
r = truth.simulate(np.linspace(0, 1.6, 17), unload=True)
rows = []
for trial in (1, 2, 3):
    for k in range(len(r)):
        ph, f = r.phase[k], round(float(r.force_n[k]), 9)
        rows.append((ph, trial, f, "theta_deg", None, r.theta_deg[k] + rng.normal(0, 0.5)))
        for j in range(r.n_notches):
            for c, corner in ((2, "O2"), (3, "O3")):
                for axis, xy in ((0, "x"), (1, "y")):
                    rows.append((ph, trial, f, f"{xy}_{corner}_mm", j + 1, r.points[k, j, c, axis] + rng.normal(0, 0.03)))
df = pd.DataFrame(rows, columns=["phase", "trial", "force_N", "quantity", "notch", "value"])
df["notch"] = df["notch"].astype("Int64")
df["value"] = df["value"].round(6)
df.to_csv(here / "deep-notch.csv", index=False)
print(f"wrote {here / 'deep-notch.csv'}: {len(df)} rows")
