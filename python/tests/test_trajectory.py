"""Plan.trajectory(): the plan smoothed and timed, as the C++ trajectory module gives it."""
import json

import numpy as np
import pytest

import parkbench as pb


def test_a_hybrid_astar_plan_becomes_a_timed_trajectory(scenario_dir):
    scene = pb.load_scenes(scenario_dir / "perpendicular_slot.json")[0]
    plan = pb.plan(scene, "hybrid_astar")
    t = plan.trajectory()
    assert t.points.shape[1] == 8 and t.points.shape[0] > 100
    times = t.points[:, 0]
    assert np.all(np.diff(times) > 0) and times[-1] == pytest.approx(t.duration_s)
    assert tuple(t.points[0, 1:4]) == pytest.approx(tuple(plan.path[0, :3]))
    assert tuple(t.points[-1, 1:4]) == pytest.approx(tuple(plan.path[-1, :3]), abs=1e-6)
    assert np.abs(t.points[:, 4]).max() <= 2.0 + 1e-9  # the default speed limit
    assert np.abs(t.points[:, 5]).max() <= 1.0 + 1e-9  # the default acceleration limit
    assert set(np.unique(t.points[:, 7])) <= {-1.0, 1.0}
    assert np.all(t.points[:, 4] * t.points[:, 7] >= 0)  # the speed is signed by the gear
    assert t.segments and {"gear", "outcome", "length_m", "cruise_mps"} <= set(t.segments[0])
    assert t.to_csv().startswith("t_s,x_m,y_m,yaw_rad,v_mps,a_mps2,steer_rad,gear\n")
    assert len(t.to_csv().splitlines()) == len(t.points) + 1
    assert json.loads(t.to_json())["duration_s"] == pytest.approx(t.duration_s)
    assert "<svg" in t.speed_svg() and "<svg" in t.curvature_svg()
    # TPCAP allows 2.5 m/s; a coarser sampling has fewer samples over the same drive.
    assert plan.trajectory(limits="tpcap").duration_s <= t.duration_s
    coarse = plan.trajectory(dt_s=0.2)
    assert len(coarse.points) < len(t.points)
    assert coarse.duration_s == pytest.approx(t.duration_s)
    slow = plan.trajectory({"limits": {"max_speed_mps": 0.5}})
    assert np.abs(slow.points[:, 4]).max() <= 0.5 + 1e-9 and slow.duration_s > t.duration_s


def test_trajectory_settings_are_checked(scenario_dir):
    plan = pb.plan(scenario_dir / "perpendicular_slot.json", "hybrid_astar")
    with pytest.raises(ValueError, match="limits = 'fast'"):
        plan.trajectory(limits="fast")
    with pytest.raises(ValueError, match="dt_s"):
        plan.trajectory(dt_s=0.0)
    with pytest.raises(ValueError, match="smoother/windw_m"):
        plan.trajectory({"smoother": {"windw_m": 1.0}})
