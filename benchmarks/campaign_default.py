"""The default from-scratch campaign on each shipped gearbox against its baseline, in one record.

    PYTHONPATH=. python benchmarks/campaign_default.py [--campaigns marine aero] [--out FILE.json]
    -> benchmarks/results/campaign_default.json

Each campaign runs as `webgear campaign run NAME --from-scratch` does (its default budget, its own
search model: the campaign's batched harmonic balance with a learned correction), into a temporary
run folder. Recorded per gearbox: the baseline's and the recommended design's verified robust
imbalance, the recommended ring, the budget given, spent and why it stopped, the wall and CPU
time and the load average over the run. Resumable by gearbox: a gearbox already in the output
file is not run again (delete its entry, or the file, to rerun it).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from benchmarks._harness import RESULTS, write  # noqa: E402


def _one(name: str) -> dict:
    from webgear.optimize.campaign import run_campaign
    with tempfile.TemporaryDirectory() as tmp:
        t0, c0, l0 = time.perf_counter(), time.process_time(), os.getloadavg()
        res = run_campaign(name, Path(tmp) / "run", from_scratch=True, progress=False)
        wall, cpu, l1 = time.perf_counter() - t0, time.process_time() - c0, os.getloadavg()
    s = res.summary
    base, rec = s["baseline"]["objective"]["verified"], s["recommended"]["objective"]["verified"]
    return {"status": res.status, "baseline_verified": base, "recommended_verified": rec,
            "ratio_to_baseline": rec / base, "recommended_ring": s["recommended"].get("params", {}).get("ring.material"),
            "budget": s.get("budget"), "wall_s": round(wall, 1), "cpu_s_main_process": round(cpu, 1),
            "load_average_start_end": [round(l0[0], 2), round(l1[0], 2)], "stage_s": res.timings_s}


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--campaigns", nargs="+", default=["marine", "aero"])
    p.add_argument("--out", type=Path, default=RESULTS / "campaign_default.json")
    a = p.parse_args()
    done = json.loads(a.out.read_text()).get("campaigns", {}) if a.out.is_file() else {}
    for name in a.campaigns:
        if name in done:
            print(f"{name}: already in {a.out}", file=sys.stderr)
            continue
        done[name] = _one(name)
        write("campaign_default", {"campaigns": done}, echo=False, path=a.out)   # each gearbox kept as it ends
        r = done[name]
        print(f"{name}: {r['recommended_verified']:.4f} verified against the baseline's {r['baseline_verified']:.4f} "
              f"in {r['wall_s']:.0f} s ({r['budget']})", file=sys.stderr)
    write("campaign_default", {"campaigns": done}, path=a.out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
