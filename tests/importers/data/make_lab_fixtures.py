"""Write the fixtures that look like other labs' logs, one folder each under this one.

- ``unity2p/``: a Unity two-player table task, one file per player and session, each with
  the player's own hand and the partner's (network-replicated) hand, on clocks a few
  milliseconds apart; ``examples/mappings/unity2p.toml`` merges the files on time.
- ``reach/``: a tab-separated single-person reach-to-grasp log in millimetres with decimal
  commas, whose millisecond clock restarts every trial (``reach.toml``).
- ``optical/``: an optical motion-capture export with one file per body segment and trial,
  120 Hz, no time column, an occlusion flag column (``optical.toml``).
- ``mocap/``: the same kind of task as a C3D file, an OptiTrack Motive CSV and a Vicon
  Nexus trajectory CSV (``c3d.toml``, ``motive.toml``, ``vicon.toml``).

Pick-and-place trials come from tests/events/synthetic.py; each log's world coordinates are
the inverse of its mapping's transform, so importing with the mapping gives the table
frame back. Run from the repository root with
``PYTHONPATH=. .venv/bin/python tests/importers/data/make_lab_fixtures.py``.
"""

from __future__ import annotations

import csv
from pathlib import Path

import c3d
import numpy as np
import pandas as pd

from papa_analysis.importers.mapping import read_mapping
from tests.events.synthetic import Scenario, synthetic_block

HERE = Path(__file__).parent
MAPPINGS = HERE.parents[2] / "examples" / "mappings"
POINTS = ("hand_A", "hand_B", "disc")
SCENARIOS = [Scenario("pass", "A", "M", 0.40), Scenario("direct", "B", "R", 0.50)]
PARTICIPANTS = pd.DataFrame(
    {
        "participant_id": ["P01", "P02", "P03", "P04", "P07"],
        "height_m": [1.62, 1.80, 1.71, 1.75, 1.68],
        "arm_length_m": [0.66, 0.74, 0.70, 0.72, 0.69],
    }
)


def _world(mapping: str, xyz: np.ndarray) -> np.ndarray:
    return read_mapping(MAPPINGS / mapping).transform.invert(xyz)


def _tracks(seed: int) -> tuple[pd.DataFrame, pd.DataFrame]:
    frames, trials = synthetic_block(SCENARIOS, seed=seed)
    return frames, trials


def _at(frames: pd.DataFrame, trial: int, point: str, times: np.ndarray) -> np.ndarray:
    """A point's position at ``times`` (linear between the synthetic samples)."""
    part = frames[(frames["trial"] == trial) & (frames["point"] == point)]
    t = part["time"].to_numpy()
    return np.column_stack([np.interp(times, t, part[c].to_numpy()) for c in "xyz"])


def _participants(folder: Path, ids: list[str]) -> None:
    PARTICIPANTS[PARTICIPANTS["participant_id"].isin(ids)].to_csv(
        folder / "participants.csv", index=False
    )


def unity_two_player() -> None:
    folder = HERE / "unity2p"
    folder.mkdir(exist_ok=True)
    frames, trials = _tracks(seed=3)
    rng = np.random.default_rng(3)
    for player, own, partner, self_id, other_id, lag in (
        ("A", "hand_A", "hand_B", "P01", "P02", 0.0),
        ("B", "hand_B", "hand_A", "P02", "P01", 0.004),
    ):
        parts = []
        for row in trials.itertuples():
            span = frames.loc[frames["trial"] == row.trial, "time"]
            t = np.arange(span.min() + lag, span.max(), 1 / 72) + rng.uniform(0, 1e-3)
            part = pd.DataFrame({"Time": np.round(t, 5), "Block": 1, "Trial": row.trial})
            part["Self"], part["Partner"] = self_id, other_id
            mine = _world("unity2p.toml", _at(frames, row.trial, own, t))
            # the partner's hand arrives over the network at half the frame rate
            theirs = _world("unity2p.toml", _at(frames, row.trial, partner, t))
            theirs[1::2] = theirs[0:-1:2]
            for name, xyz in (("OwnHand", mine), ("PartnerHand", theirs)):
                for k, axis in enumerate("xyz"):
                    part[f"{name}_{axis}"] = np.round(xyz[:, k], 5)
            if player == "A":
                disc = _world("unity2p.toml", _at(frames, row.trial, "disc", t))
                for k, axis in enumerate("xyz"):
                    part[f"Disc_{axis}"] = np.round(disc[:, k], 5)
                part["Event"] = ""
                part.loc[0, "Event"] = "Appear"
                if np.isfinite(row.place_time):
                    part.loc[int(np.searchsorted(t, row.place_time)), "Event"] = "Place"
            parts.append(part)
        pd.concat(parts).to_csv(folder / f"table_S01_{player}.csv", index=False)
    _participants(folder, ["P01", "P02"])


def reach() -> None:
    """One person reaching for an object and back, 100 Hz, a clock restarting every trial."""
    folder = HERE / "reach"
    folder.mkdir(exist_ok=True)
    rng = np.random.default_rng(7)
    rows = []
    for trial in range(1, 5):
        t = np.arange(0.0, 1.8, 0.01)  # at rest for 0.1 s before the reach and after
        s = np.clip((t - 0.1) / 0.8, 0, 1)
        back = np.clip((t - 0.9) / 0.8, 0, 1)
        jerk = lambda u: 10 * u**3 - 15 * u**4 + 6 * u**5  # noqa: E731
        start, goal = np.array([0.30, 0.15]), np.array([0.55 + 0.05 * trial, 0.35])
        xy = start + np.outer(jerk(s) - jerk(back), goal - start)
        # the lift follows the same minimum-jerk timing, so the hand is still at both ends
        z = 0.03 + 0.08 * np.sin(np.pi * jerk(s)) + 0.08 * np.sin(np.pi * jerk(back))
        table = np.column_stack([xy, z]) + rng.normal(0, 3e-4, (t.size, 3))
        world = _world("reach.toml", table)
        obj = _world("reach.toml", np.tile([*goal, 0.04], (t.size, 1)))
        for k in range(t.size):
            rows.append(
                [trial, f"{t[k] * 1000:.0f}", *(f"{v:.2f}" for v in world[k]), *obj[k].round(2)]
            )
    header = ["Trial", "t_ms", "Wrist_X", "Wrist_Y", "Wrist_Z", "Obj_X", "Obj_Y", "Obj_Z"]
    with (folder / "reach_P07.tsv").open("w", newline="") as fh:
        writer = csv.writer(fh, delimiter="\t")
        writer.writerow(header)
        for r in rows:
            writer.writerow([str(v).replace(".", ",") for v in r])
    _participants(folder, ["P07"])


def _even(frames: pd.DataFrame, trial: int, rate: float) -> np.ndarray:
    span = frames.loc[frames["trial"] == trial, "time"]
    return span.min() + np.arange(int((span.max() - span.min()) * rate)) / rate


def optical() -> None:
    folder = HERE / "optical"
    folder.mkdir(exist_ok=True)
    frames, trials = _tracks(seed=5)
    for row in trials.itertuples():
        t = _even(frames, row.trial, 120.0)
        for point, segment in zip(POINTS, ("P1RHand", "P2RHand", "Disc"), strict=True):
            xyz = _world("optical.toml", _at(frames, row.trial, point, t))
            out = pd.DataFrame(np.round(xyz, 2), columns=["X", "Y", "Z"])
            out["Occluded"] = 0
            if point == "hand_B":
                out.loc[40:44, ["X", "Y", "Z"]] = 0.0  # the system writes zeros when lost
                out.loc[40:44, "Occluded"] = 1
            out.to_csv(folder / f"S01_P03_P04_B1_T{row.trial:02d}_{segment}.csv", index=False)
    _participants(folder, ["P03", "P04"])


def _mocap_trials(rate: float, mapping: str) -> list[tuple[int, np.ndarray]]:
    """Per trial, ``(frames, 3 markers, 3)`` in the mapping's world frame at ``rate``."""
    frames, trials = _tracks(seed=9)
    out = []
    for row in trials.itertuples():
        t = _even(frames, row.trial, rate)
        xyz = [_world(mapping, _at(frames, row.trial, p, t)) for p in POINTS]
        out.append((row.trial, np.stack(xyz, axis=1)))
    return out


def write_c3d(folder: Path) -> None:
    for trial, xyz in _mocap_trials(100.0, "c3d.toml"):
        writer = c3d.Writer(point_rate=100.0, point_units="mm  ")
        writer.set_point_labels(["RHandA", "RHandB", "Disc"])
        points = np.zeros((xyz.shape[0], 3, 5), dtype=np.float32)
        points[:, :, :3] = xyz
        points[30:33, 1, 3] = -1  # marker RHandB lost for three frames
        writer.add_frames([(p, np.zeros((0, 0), dtype=np.float32)) for p in points])
        with (folder / f"S02_B1_T{trial:02d}.c3d").open("wb") as fh:
            writer.write(fh)


def write_motive(folder: Path) -> None:
    names = ["HandA", "HandB", "Disc"]
    for trial, xyz in _mocap_trials(120.0, "motive.toml"):
        n = xyz.shape[0]
        meta = [
            "Format Version", "1.23", "Take Name", f"Take T{trial}", "Capture Frame Rate",
            "120.000000", "Export Frame Rate", "120.000000", "Total Exported Frames", str(n),
            "Rotation Type", "Quaternion", "Length Units", "Meters", "Coordinate Space", "Global",
        ]  # fmt: skip
        kinds = ["Rotation"] * 4 + ["Position"] * 3 + ["Mean Marker Error"]
        rows = [meta, [], ["", "Type", *(["Rigid Body"] * 8 * 3)]]
        rows.append(["", "Name", *[n_ for n_ in names for _ in range(8)]])
        rows.append(["", "ID", *[str(i + 1) for i in range(3) for _ in range(8)]])
        rows.append(["", "", *kinds * 3])
        rows.append(["Frame", "Time (Seconds)", *(["X", "Y", "Z", "W", "X", "Y", "Z", ""] * 3)])
        for k in range(n):
            cells = [str(k), f"{k / 120:.6f}"]
            for j in range(3):
                pos = [f"{v:.6f}" for v in xyz[k, j]]
                if j == 1 and 50 <= k < 53:
                    pos = ["", "", ""]  # Motive leaves a lost rigid body's cells empty
                cells += ["0.0", "0.0", "0.0", "1.0", *pos, "0.0001"]
            rows.append(cells)
        with (folder / f"S03_B1_T{trial:02d}_motive.csv").open("w", newline="") as fh:
            csv.writer(fh).writerows(rows)


def write_vicon(folder: Path) -> None:
    labels = ["Sub1:RFIN", "Sub2:RFIN", "Disc:Centre"]
    for trial, xyz in _mocap_trials(100.0, "vicon.toml"):
        rows = [["Trajectories"], ["100"], ["", "", *[c for lb in labels for c in (lb, "", "")]]]
        rows.append(["Frame", "Sub Frame", *(["X", "Y", "Z"] * 3)])
        rows.append(["", "", *(["mm"] * 9)])
        for k in range(xyz.shape[0]):
            cells = [str(k + 1), "0", *(f"{v:.3f}" for v in xyz[k].ravel())]
            if 20 <= k < 22:
                cells[5:8] = ["", "", ""]  # a gap Nexus did not fill
            rows.append(cells)
        with (folder / f"S04_B1_T{trial:02d}_vicon.csv").open("w", newline="") as fh:
            csv.writer(fh).writerows(rows)


def mocap() -> None:
    folder = HERE / "mocap"
    folder.mkdir(exist_ok=True)
    write_c3d(folder)
    write_motive(folder)
    write_vicon(folder)
    _participants(folder, ["P01", "P02"])


def main() -> None:
    unity_two_player()
    reach()
    optical()
    mocap()


if __name__ == "__main__":
    main()
