"""Write the robustness study's tuned arms (conf/arm/*_tuned.yaml) from prr-tune results.

    python scripts/tuned_arms.py outputs/tune3/as/tuned.json outputs/tune3/adaptive/tuned.json \
        outputs/tune3/pd/tuned.json

Each arm is the tuned controller with its best gains; ``matched_tuned`` is the gain-matched
plain adaptive controller of the tuned A-S gains (``controller=adaptive_matched``).
"""

from __future__ import annotations

import sys
from pathlib import Path

from prr_experiments.tuning.record import read_tuned

ARMS = Path(__file__).resolve().parents[1] / "conf" / "arm"


def arm_yaml(name: str, controller: str, gains: dict, source: str, note: str) -> str:
    lines = [
        "# @package _global_",
        f"# Study arm: {note}, tuned by prr-tune on experiment=robustness_train",
        f"# (written by scripts/tuned_arms.py from {source}).",
        "defaults:",
        f"  - override /controller: {controller}",
        "study:",
        f"  arm: {name}",
        "controller:",
    ]
    lines += [f"  {key}: {value!r}" for key, value in gains.items()]
    return "\n".join(lines) + "\n"


def main(paths: list[str]) -> None:
    for path in paths:
        records = read_tuned(Path(path))
        if records is None:
            raise SystemExit(f"tuned_arms.py: {path} does not exist")
        for controller, result in records.items():
            gains = result.gains
            written = {f"{controller}_tuned": (controller, f"{controller} at its best")}
            if controller == "as":
                written["matched_tuned"] = (
                    "adaptive_matched",
                    "plain adaptive with the tuned A-S's e_dot and e gains",
                )
            for name, (kind, note) in written.items():
                (ARMS / f"{name}.yaml").write_text(arm_yaml(name, kind, gains, path, note))
                print(f"wrote {ARMS / name}.yaml")


if __name__ == "__main__":
    main(sys.argv[1:])
