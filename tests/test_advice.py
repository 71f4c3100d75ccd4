"""Every error's advice fits the command that prints it (issue 16 item 2)."""

from __future__ import annotations

from conftest import assert_one_line_error, run


def test_sweep_on_a_map_with_a_blocked_corner_does_not_advise_start(capsys, tmp_path):
    corner = tmp_path / "corner.txt"
    corner.write_text("1 0 0\n0 0 0\n0 0 0\n")
    code, out, err = run(capsys, "sweep", "--maps", corner, "--param", "beta=1", "--seeds", "1",
                         "--out", tmp_path / "o", "--no-progress")
    line = assert_one_line_error(code, out, err, ["corner to corner", "--maps"])
    assert "--start ROW,COL" not in line


def test_sweep_at_a_port_that_is_not_a_dask_scheduler_is_one_line_not_a_hang(capsys, tmp_path):
    import socket

    with socket.socket() as silent:  # accepts connections, never says a word
        silent.bind(("127.0.0.1", 0))
        silent.listen(4)
        port = silent.getsockname()[1]
        code, out, err = run(capsys, "sweep", "--maps", "demo20", "--param", "beta=1", "--seeds", "1",
                             "--out", tmp_path / "o", "--no-progress", "--scheduler", f"tcp://127.0.0.1:{port}")
    assert_one_line_error(code, out, err, ["cannot reach the dask scheduler", "no answer within"])


def test_cover_bench_force_replaces_a_generated_map_file_antpath_did_not_write(capsys, tmp_path):
    maps = tmp_path / "o" / "maps"
    maps.mkdir(parents=True)
    (maps / "plan_0_rooms.png").write_bytes(b"not ours")
    argv = ["cover-bench", "--generate", "1", "--seed", "0", "--plan-size", "6,5", "--plan-rooms", "1,2",
            "--radius-m", "0.3", "--order", "nn2opt", "--out", tmp_path / "o", "--no-progress"]
    code, out, err = run(capsys, *argv)
    assert_one_line_error(code, out, err, ["--force"])
    code, out, err = run(capsys, *argv, "--force")
    assert code == 0, err
    assert (maps / "plan_0_rooms.png").read_bytes()[:4] == b"\x89PNG"
