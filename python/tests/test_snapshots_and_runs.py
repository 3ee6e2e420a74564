"""Pictures from the command line's Cairo drawing, and many runs on C++ threads into pandas."""

import io

import numpy as np
import pandas as pd
import pytest

import stigmergy
from conftest import run_cli


def test_snapshot_png_is_the_command_lines_picture(tmp_path):
    status, _, err = run_cli("run", "--controller", "rules", "--seed", 2, "--max-minutes", 3,
                             "--snapshots", "3", "--snapshot-formats", "png", "--out", tmp_path / "run")
    assert status == 0, err
    sim = stigmergy.Simulation(controller="rules", seed=2)
    sim.run(max_minutes=3)
    png = sim.snapshot_png()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    assert png == (tmp_path / "run" / "snapshot-03.png").read_bytes()


def test_snapshot_array_holds_the_pngs_pixels():
    import matplotlib.image

    sim = stigmergy.Simulation(controller="immune", seed=1)
    sim.step(2500)
    pixels = sim.snapshot_array(width_px=400, sensors=True)
    assert pixels.dtype == np.uint8 and pixels.ndim == 3 and pixels.shape[1] == 400 and pixels.shape[2] == 4
    assert (pixels[..., 3] == 255).all() and pixels.flags.owndata is False and pixels.flags.writeable
    decoded = matplotlib.image.imread(io.BytesIO(sim.snapshot_png(width_px=400, sensors=True)), format="png")
    np.testing.assert_array_equal(pixels[..., :3], np.rint(decoded[..., :3] * 255).astype(np.uint8))


def test_run_many_gives_each_run_as_alone_whatever_the_threads():
    paper = stigmergy.Scenario.paper()
    kwargs = dict(controller=["random", "immune"], robots=[1, 2], seeds=[1, 2], max_minutes=4)
    one = stigmergy.run_many(paper, threads=1, **kwargs)
    two = stigmergy.run_many(paper, threads=2, **kwargs)
    pd.testing.assert_frame_equal(one, two)
    assert len(one) == 8
    assert list(one.columns) == ["controller", "robots", "seed", "minutes_to_single_cluster", "minutes_recorded",
                                 "final_clusters", "final_largest_cluster", "pickups", "drops", "wall_contacts",
                                 "robot_contacts", "steps"]
    assert str(one.minutes_to_single_cluster.dtype) == "Int64"
    assert one[["controller", "robots", "seed"]].values.tolist()[:3] == [["random", 1, 1], ["random", 1, 2],
                                                                       ["random", 2, 1]]
    for row in one.itertuples():
        alone = stigmergy.Simulation(paper, controller=row.controller, robots=row.robots, seed=row.seed).run(
            max_minutes=4).to_dict()
        ours = {k: getattr(row, k) for k in alone}
        ours["minutes_to_single_cluster"] = (None if pd.isna(ours["minutes_to_single_cluster"])
                                             else ours["minutes_to_single_cluster"])
        assert ours == alone


def test_run_many_with_the_minutes():
    runs, minutes = stigmergy.run_many(stigmergy.Scenario.paper(), "rules", seeds=range(3), max_minutes=5,
                                       minutes=True)
    assert len(runs) == 3 and list(minutes.columns) == ["controller", "robots", "seed", "minute", "clusters",
                                                        "largest_cluster"]
    assert len(minutes) == sum(r.minutes_recorded + 1 for r in runs.itertuples())
    first = stigmergy.Simulation(controller="rules", seed=0).run(max_minutes=5).minutes
    np.testing.assert_array_equal(minutes[minutes.seed == 0][["minute", "clusters", "largest_cluster"]].values,
                                  first.values)


def test_run_many_bad_input():
    paper = stigmergy.Scenario.paper()
    with pytest.raises(TypeError, match="run_many runs in C\\+\\+ threads"):
        stigmergy.run_many(paper, lambda scenario: None, seeds=[1])
    with pytest.raises(stigmergy.InputError, match='run_many: controller = nope'):
        stigmergy.run_many(paper, "nope", seeds=[1])
    with pytest.raises(stigmergy.InputError, match="run_many: robots.count = -1"):
        stigmergy.run_many(paper, "random", robots=-1, seeds=[1])
    with pytest.raises(stigmergy.InputError, match="seed = -4"):
        stigmergy.run_many(paper, "random", seeds=[1, -4])
    with pytest.raises(stigmergy.InputError, match="threads = 0"):
        stigmergy.run_many(paper, "random", seeds=[1], threads=0)
    assert len(stigmergy.run_many(paper, "random", seeds=[])) == 0
