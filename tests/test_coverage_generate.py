"""The seeded floor-plan generator: determinism, reachable rooms, doors, ROS round trip, no clobbering."""

from __future__ import annotations

import argparse

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import ndimage

import antpath
from antpath.cli.generate import add_parser, parse_rooms
from antpath.errors import AntpathError, InvalidParameter, OutputExists, UnsupportedOutput
from antpath.io.floorplan import generate_floorplan, save_floorplan

SMALL = dict(width_m=9.0, height_m=7.0, rooms=(3, 5))
SEEDS = range(8)


@pytest.fixture(scope="module")
def plans():
    return {seed: generate_floorplan(seed, keepout=True, **SMALL) for seed in SEEDS}


def _admissible(blocked: np.ndarray, radius_cells: float) -> np.ndarray:
    # the contract: distance from the cell centre to the nearest blocked centre > r, the
    # outside of the map blocked
    return ndimage.distance_transform_edt(np.pad(~blocked, 1))[1:-1, 1:-1] > radius_cells


def _reachable_from(admissible: np.ndarray, start: tuple[int, int]) -> np.ndarray:
    """8-connected moves without corner cutting, by breadth-first search (no scipy shortcut)."""
    seen = np.zeros_like(admissible)
    seen[start] = True
    frontier = [start]
    h, w = admissible.shape
    while frontier:
        nxt = []
        for r, c in frontier:
            for dr in (-1, 0, 1):
                for dc in (-1, 0, 1):
                    rr, cc = r + dr, c + dc
                    if not (0 <= rr < h and 0 <= cc < w) or seen[rr, cc] or not admissible[rr, cc]:
                        continue
                    if dr and dc and not (admissible[r + dr, c] and admissible[r, c + dc]):
                        continue  # a diagonal that cuts a corner
                    seen[rr, cc] = True
                    nxt.append((rr, cc))
        frontier = nxt
    return seen


def test_same_seed_same_bytes(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir()
    b.mkdir()
    written_a = save_floorplan(generate_floorplan(11, keepout=True, **SMALL), a / "house.yaml")
    written_b = save_floorplan(generate_floorplan(11, keepout=True, **SMALL), b / "house.yaml")
    assert len(written_a) == 4
    for pa, pb in zip(written_a, written_b):
        assert pa.read_bytes() == pb.read_bytes(), pa.name


def test_different_seeds_differ(plans):
    grids = [plans[s].grid.blocked for s in SEEDS]
    for i in range(len(grids)):
        for j in range(i + 1, len(grids)):
            assert grids[i].shape != grids[j].shape or (grids[i] != grids[j]).any(), (i, j)


@pytest.mark.parametrize("seed", SEEDS)
def test_every_room_reachable_for_a_robot_of_radius_0_3_m(plans, seed):
    plan = plans[seed]
    radius = 0.3 / plan.grid.resolution
    for blocked in (plan.grid.blocked, plan.grid.blocked | plan.keepout):  # with and without keepout
        admissible = _admissible(blocked, radius)
        start = tuple(np.argwhere(admissible & (plan.rooms == 1))[0])
        reachable = _reachable_from(admissible, start)
        assert (reachable == admissible).all(), "an admissible pocket cannot be reached"
        for room in range(1, plan.n_rooms + 1):
            inside = reachable & (plan.rooms == room)
            # a real share of the room, not a sliver through a door
            assert inside.sum() * plan.grid.resolution**2 > 0.5, f"room {room} of seed {seed}"


def test_rooms_within_the_requested_count_and_varied(plans):
    counts = [plans[s].n_rooms for s in SEEDS]
    assert all(3 <= n <= 5 for n in counts)
    sizes = np.concatenate([np.bincount(plans[s].rooms.ravel())[1:] for s in SEEDS])
    assert sizes.max() > 2 * sizes.min()  # rooms of varied sizes


def test_doors_are_openings_between_two_rooms(plans):
    for seed in SEEDS:
        plan = plans[seed]
        assert len(plan.doors) >= plan.n_rooms - 1
        free = ~plan.grid.blocked
        closed = free.copy()
        for r0, c0, r1, c1 in plan.doors:
            assert free[r0:r1, c0:c1].all()
            width_m = max(r1 - r0, c1 - c0) * plan.grid.resolution
            assert 0.8 - 1e-9 <= width_m <= 1.0 + 1e-9
            vertical = (r1 - r0) > (c1 - c0)
            sides = ((plan.rooms[r0, c0 - 1], plan.rooms[r0, c1]) if vertical
                     else (plan.rooms[r0 - 1, c0], plan.rooms[r1, c0]))
            assert sides[0] != sides[1] and min(sides) > 0
            closed[r0:r1, c0:c1] = False
        # with every door shut, no two rooms share a free region: the walls are closed
        labels, _ = ndimage.label(closed)
        for room in range(1, plan.n_rooms + 1):
            parts = set(np.unique(labels[(plan.rooms == room) & closed])) - {0}
            others = set(np.unique(labels[(plan.rooms != room) & (plan.rooms > 0) & closed])) - {0}
            assert not parts & others, f"seed {seed}: room {room} joins another without a door"


def test_furniture_adds_obstacles_to_the_same_rooms():
    bare = generate_floorplan(4, furniture=False, **SMALL)
    furnished = generate_floorplan(4, **SMALL)
    assert (bare.rooms == furnished.rooms).all()
    assert (furnished.grid.blocked >= bare.grid.blocked).all()
    assert furnished.grid.blocked.sum() > bare.grid.blocked.sum()
    assert furnished.unknown.any() and (furnished.unknown <= furnished.grid.blocked).all()


def test_round_trip_through_save_floorplan_and_load_map(tmp_path, plans):
    plan = plans[2]
    written = save_floorplan(plan, tmp_path / "house.yaml")
    assert [p.name for p in written] == ["house.yaml", "house.pgm", "house_keepout.yaml", "house_keepout.pgm"]
    grid = antpath.load_map(tmp_path / "house.yaml")
    assert grid.shape == plan.grid.shape
    assert (grid.blocked == plan.grid.blocked).all()
    assert grid.resolution == plan.grid.resolution and grid.origin == plan.grid.origin
    pixels = np.asarray(__import__("PIL.Image").Image.open(written[1]))
    assert set(np.unique(pixels)) == {0, 205, 254}  # free, occupied and unknown, as map_saver writes


def test_keepout_mask_is_written_shaped_like_the_map(tmp_path, plans):
    plan = plans[5]
    assert plan.keepout is not None and plan.keepout.any()
    save_floorplan(plan, tmp_path / "flat.yml")
    mask = antpath.load_map(tmp_path / "flat_keepout.yml")
    assert mask.shape == plan.grid.shape
    assert mask.resolution == plan.grid.resolution and mask.origin == plan.grid.origin
    assert (mask.blocked == plan.keepout).all()  # occupied = forbidden, everything else free
    assert not plan.keepout[plan.grid.blocked & plan.unknown & (plan.rooms == 0)].any()  # not outside


def test_no_keepout_no_mask_file(tmp_path):
    written = save_floorplan(generate_floorplan(1, **SMALL), tmp_path / "house.yaml")
    assert [p.name for p in written] == ["house.yaml", "house.pgm"]
    assert not (tmp_path / "house_keepout.yaml").exists()


def test_overwrite_of_a_foreign_file_is_refused(tmp_path):
    plan = generate_floorplan(1, **SMALL)
    foreign = tmp_path / "house.pgm"
    foreign.write_bytes(b"P5\n2 1\n255\n\x00\xff")  # somebody's map image
    with pytest.raises(OutputExists, match="house.pgm exists"):
        save_floorplan(plan, tmp_path / "house.yaml")
    assert foreign.read_bytes() == b"P5\n2 1\n255\n\x00\xff"
    assert not (tmp_path / "house.yaml").exists()  # nothing half-written
    save_floorplan(plan, tmp_path / "house.yaml", force=True)
    assert antpath.load_map(tmp_path / "house.yaml").shape == plan.grid.shape
    save_floorplan(generate_floorplan(2, **SMALL), tmp_path / "house.yaml")  # its own output: replaced
    assert (antpath.load_map(tmp_path / "house.yaml").blocked == generate_floorplan(2, **SMALL).grid.blocked).all()


@pytest.mark.parametrize("kwargs, match", [
    (dict(seed=-1), "seed"),
    (dict(seed=1.5), "seed"),
    (dict(seed=0, rooms=(5, 2)), "rooms"),
    (dict(seed=0, rooms=("a", 2)), "rooms"),
    (dict(seed=0, width_m=1.0), "width_m"),
    (dict(seed=0, height_m=float("nan")), "height_m"),
    (dict(seed=0, resolution=0.5), "resolution"),
    (dict(seed=0, width_m=400.0, height_m=400.0, resolution=0.01), "cells"),
    (dict(seed=0, width_m=6.0, height_m=5.0, rooms=(12, 12)), "do not fit"),
])
def test_bad_parameters_are_typed_errors(kwargs, match):
    with pytest.raises(InvalidParameter, match=match):
        generate_floorplan(**kwargs)


def test_save_needs_a_yaml_name(tmp_path):
    with pytest.raises(UnsupportedOutput, match=r"\.yaml"):
        save_floorplan(generate_floorplan(0, **SMALL), tmp_path / "house.png")
    assert not list(tmp_path.iterdir())


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="antpath")
    add_parser(parser.add_subparsers(dest="command"))
    return parser


def test_cli_writes_and_reports(tmp_path, capsys):
    out = tmp_path / "house.yaml"
    args = _parser().parse_args(["generate", "floorplan", "--seed", "3", "--out", str(out), "--keepout",
                                 "--width-m", "9", "--height-m", "7", "--rooms", "3,5"])
    assert args.run(args) == 0
    text = capsys.readouterr().out
    assert "house.pgm" in text and "house_keepout.yaml" in text and "180 x 140 cells" in text
    assert "free area" in text and "rooms" in text
    assert (antpath.load_map(out).blocked == generate_floorplan(3, keepout=True, **SMALL).grid.blocked).all()


def test_cli_bad_input_raises_typed_errors(tmp_path):
    with pytest.raises(InvalidParameter, match="--rooms"):
        parse_rooms("three")
    (tmp_path / "house.yaml").write_text("image: house.pgm\nresolution: 0.05\n")
    args = _parser().parse_args(["generate", "floorplan", "--seed", "1", "--out", str(tmp_path / "house.yaml")])
    with pytest.raises(AntpathError, match="exists"):
        args.run(args)


@pytest.mark.parametrize("argv, message", [
    (["--out", "h.png"], "a ROS map is a .yaml"),
    (["--out", "h.yaml", "--rooms", "5,2"], "rooms must satisfy"),
    (["--out", "h.yaml", "--width-m", "1"], "width_m must lie between"),
    (["--out", "h.yaml", "--seed", "-3"], "seed must be a non-negative"),
])
def test_main_reports_bad_input_in_one_line(tmp_path, capsys, monkeypatch, argv, message):
    from antpath import cli

    # the lead wires the subcommand in; until then the test does
    monkeypatch.setitem(cli.SUBCOMMANDS, "generate", add_parser)
    argv = ["generate", "floorplan", "--seed", "0", *argv]
    argv[argv.index("--out") + 1] = str(tmp_path / argv[argv.index("--out") + 1])
    code = cli.main(argv)
    captured = capsys.readouterr()
    assert code == 2 and captured.out == ""
    assert captured.err.count("\n") == 1 and captured.err.startswith("antpath: error: ")
    assert message in captured.err
    assert not list(tmp_path.iterdir())


def test_main_without_a_kind_is_a_usage_error(capsys, monkeypatch):
    from antpath import cli

    monkeypatch.setitem(cli.SUBCOMMANDS, "generate", add_parser)
    assert cli.main(["generate"]) == 2
    assert "KIND" in capsys.readouterr().err


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**31), width=st.floats(4.0, 12.0), height=st.floats(4.0, 9.0),
       resolution=st.sampled_from([0.05, 0.1]), keepout=st.booleans())
def test_property_every_room_reachable_on_any_plan(seed, width, height, resolution, keepout):
    plan = generate_floorplan(seed, width_m=width, height_m=height, resolution=resolution,
                              rooms=(1, 6), keepout=keepout)
    blocked = plan.grid.blocked | (plan.keepout if keepout else False)
    admissible = _admissible(blocked, 0.3 / resolution)
    labels, n = ndimage.label(admissible)
    assert n == 1
    assert set(np.unique(plan.rooms[admissible])) >= set(range(1, plan.n_rooms + 1))
    assert plan.grid.shape == (round(height / resolution), round(width / resolution))
