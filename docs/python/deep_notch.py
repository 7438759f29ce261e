"""A notch cut deeper than drawn, as a sidenotch effect written in Python (docs/python.md)."""

import sidenotch


@sidenotch.register_effect
class DeepNotch(sidenotch.Effect):
    name = "deep_notch"
    summary = "notch 3 cut dg_mm deeper than drawn (one electrode pass too many)"
    signature = "notch 3 bends more than the model from the first tensions on"
    params = {
        "dg_mm": sidenotch.Param(0.0, range=(-0.5, 0.5), fit=(-0.15, 0.15), typical=(-0.15, 0.15), doc="extra depth of notch 3, mm"),
    }

    def spec(self, spec):
        spec["notches"][2]["depth_mm"] += self.dg_mm
