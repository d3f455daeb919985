"""Write the robustness study's tuned arms (conf/arm/*_tuned.yaml) from prr-tune results.

    python scripts/tuned_arms.py outputs/tune5/as/tuned.json outputs/tune5/adaptive/tuned.json \
        outputs/tune5/pd/tuned.json outputs/tune5/cross_coupled/tuned.json \
        outputs/tune5/contouring/tuned.json

Each arm is the tuned controller with its best gains; a synchronizing law's diagonal partner
(``matched_tuned``: the gain-matched plain adaptive controller of the tuned A-S gains,
``cross_coupled_diagonal_tuned``, ``contouring_diagonal_tuned``) carries its law's tuned gains.
"""

from __future__ import annotations

import sys
from pathlib import Path

from prr_experiments.tuning.record import read_tuned

ARMS = Path(__file__).resolve().parents[1] / "conf" / "arm"
#: A synchronizing law's diagonal partner arm (SPEC 15) and its controller: the law's tuned gains
#: with the inter-leg part removed (A-S's partner is the gain-matched plain adaptive law).
PARTNERS = {
    "as": ("matched_tuned", "adaptive_matched"),
    "cross_coupled": ("cross_coupled_diagonal_tuned", "cross_coupled_diagonal"),
    "contouring": ("contouring_diagonal_tuned", "contouring_diagonal"),
}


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
            if controller in PARTNERS:
                arm, kind = PARTNERS[controller]
                written[arm] = (kind, f"the diagonal partner of the tuned {controller}, its gains")
            for name, (kind, note) in written.items():
                (ARMS / f"{name}.yaml").write_text(arm_yaml(name, kind, gains, path, note))
                print(f"wrote {ARMS / name}.yaml")


if __name__ == "__main__":
    main(sys.argv[1:])
