"""Forward and inverse kinematics, TCP offset, branch selection and joint limits (lite6cli.kinematics.arm)
against docs/KINEMATICS.md §2-§6.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings

from lite6cli import kinematics as k

from .reference import (
    LIMITS,
    PHI,
    PI,
    POS_TOL,
    ROT_TOL,
    assert_same_pose,
    in_limits,
    joint_strategy,
    mdh_chain,
    pose_T,
    random_joints,
    rot_angle,
    rpy_R,
    sdh_chain,
    well_conditioned,
)

# --------------------------------------------------------------------------
# constants


def test_joint_limits_match_protocol_table():
    assert np.allclose(np.array(k.JOINT_LIMITS), LIMITS, atol=1e-12)
    assert k.MAX_JOINT_SPEED == pytest.approx(PI)
    assert k.MAX_TCP_SPEED == 500.0


def test_geometry_constants():
    assert k.L3 == pytest.approx(243.661, abs=5e-4)
    assert k.PHI == pytest.approx(1.205685, abs=5e-7)
    assert k.L2 + k.L3 == pytest.approx(443.66, abs=5e-3)


# --------------------------------------------------------------------------
# FK

FK_VECTORS = [
    ((0, 0, 0, 0, 0, 0), (87, 0, 154.2, PI, 0, 0)),
    ((PI / 3, 0, 0, 0, 0, 0), (43.5, 75.344210, 154.2, PI, 0, PI / 3)),
    ((0.1, 0.2, 0.3, 0.4, 0.5, 0.6),
     (125.605265, 24.142084, 165.122985, 2.935570, 0.356568, -0.927416)),
    ((-1.0, 0.5, 1.5, -0.7, 1.2, 2.0),
     (146.943234, -297.195264, 320.120063, 3.116135, -0.650314, -2.661625)),
]


@pytest.mark.parametrize(("joints", "pose"), FK_VECTORS)
def test_fk_vectors(joints, pose):
    got = k.fk(joints)
    assert got.shape == (6,)
    assert np.allclose(got[:3], pose[:3], atol=2e-6)
    # orientation: compare matrices (roll may come out as +pi or -pi)
    assert rot_angle(rpy_R(*got[3:]), rpy_R(*pose[3:])) < 2e-6
    T = k.fk_matrix(joints)
    assert np.allclose(T[:3, 3], pose[:3], atol=2e-6)
    assert rot_angle(T[:3, :3], rpy_R(*pose[3:])) < 2e-6


def test_zero_pose_exact():
    T = k.fk_matrix([0] * 6)
    assert np.allclose(T[:3, 3], [87.0, 0.0, 154.2], atol=1e-12)
    assert np.allclose(T[:3, :3], np.diag([1.0, -1.0, -1.0]), atol=1e-15)
    assert np.allclose(T[3], [0, 0, 0, 1])
    roll, pitch, yaw = k.fk([0] * 6)[3:]
    assert abs(abs(roll) - PI) < 1e-12
    assert abs(pitch) < 1e-12 and abs(yaw) < 1e-12


def test_fk_matches_literal_dh_chains():
    rng = np.random.default_rng(11)
    for q in random_joints(rng, 300):
        T = k.fk_matrix(q)
        assert np.allclose(T, mdh_chain(q), atol=1e-9)
        assert np.allclose(T, sdh_chain(q), atol=1e-9)
        assert np.allclose(k.link_frames(q)[-1], mdh_chain(q), atol=1e-9)
        assert_same_pose(pose_T(k.fk(q)), T, 1e-9, 1e-12)


def test_link_frames_geometry():
    frames = k.link_frames([0.3, -0.2, 0.8, 0.1, 0.4, -0.5])
    assert len(frames) == 6
    assert np.allclose(frames[1][:3, 3], [0, 0, 243.3])  # J2 axis through the shoulder
    # the wrist centre (frames 4..6 origin) is 61.5 mm behind the flange
    T6 = frames[5]
    assert np.allclose(frames[3][:3, 3], T6[:3, 3] - 61.5 * T6[:3, 2], atol=1e-9)
    assert np.allclose(frames[4][:3, 3], frames[3][:3, 3], atol=1e-9)


def test_tool_stays_vertical_when_q5_equals_q3_minus_q2():
    for q2, q3 in [(0.2, 0.9), (-0.4, 0.1), (1.0, 2.5)]:
        R = k.fk_matrix([0.7, q2, q3, 0, q3 - q2, 0])[:3, :3]
        assert np.allclose(R[:, 2], [0, 0, -1], atol=1e-12)
        R = k.fk_matrix([0.7, q2, q3, 0, q3 - q2 + 0.1, 0])[:3, :3]
        assert not np.allclose(R[:, 2], [0, 0, -1], atol=1e-3)


# --------------------------------------------------------------------------
# TCP offset


def test_tcp_offset_vectors():
    assert np.allclose(k.fk([0] * 6, (0, 0, 100, 0, 0, 0)), [87, 0, 54.2, PI, 0, 0], atol=1e-9)
    got = k.fk([0] * 6, (10, 20, 30, 0.1, 0.2, 0.3))
    assert np.allclose(got[:3], [97, -20, 124.2], atol=1e-9)
    assert rot_angle(rpy_R(*got[3:]), rpy_R(-3.041593, -0.2, -0.3)) < 1e-6
    assert got[3] == pytest.approx(-3.041593, abs=1e-6)  # no gimbal ambiguity here
    assert np.allclose(got[4:], [-0.2, -0.3], atol=1e-12)


def test_tcp_offset_composition_and_ik_both_ways():
    rng = np.random.default_rng(3)
    for q in random_joints(rng, 200):
        off = np.r_[rng.uniform(-80, 80, 3), rng.uniform(-PI, PI, 3)]
        T = k.fk_matrix(q, off)
        assert np.allclose(T, k.fk_matrix(q) @ pose_T(off), atol=1e-9)
        assert_same_pose(pose_T(k.fk(q, off)), T)
        sol = k.ik(k.fk(q, off), reference=q, tcp_offset=off)
        assert sol is not None
        assert_same_pose(k.fk_matrix(sol, off), T)
        if well_conditioned(q):
            assert np.allclose(sol, q, atol=1e-6)
        # without the offset, the same pose means a different flange
        sol0 = k.ik(k.fk(q, off), reference=q)
        if sol0 is not None and np.linalg.norm(off[:3]) > 1:
            assert not np.allclose(k.fk_matrix(sol0, off)[:3, 3], T[:3, 3], atol=1e-3)


def test_zero_offset_is_identity():
    q = [0.4, 0.3, 1.2, -0.5, 0.9, 0.2]
    assert np.array_equal(k.fk(q, [0] * 6), k.fk(q))
    assert np.array_equal(k.ik(k.fk(q), q, [0.0] * 6), k.ik(k.fk(q), q))


# --------------------------------------------------------------------------
# IK test vectors


IK_VECTORS = [
    ((400, 0, 200, PI, 0, 0), (0, 1.030588, 1.881411, 0, 0.850822, 0)),
    ((200, 0, 200, PI, 0, 0), (0, 0.173233, 0.554971, 0, 0.381738, 0)),
    ((250, -100, 150, PI, 0, -0.5), (-0.380506, 0.640247, 0.937147, 0, 0.296900, 0.119494)),
]


@pytest.mark.parametrize(("pose", "joints"), IK_VECTORS)
def test_ik_vectors(pose, joints):
    q = k.ik(pose, reference=[0] * 6)
    assert q is not None
    assert q.shape == (6,)
    assert np.allclose(q, joints, atol=1e-6)
    assert_same_pose(k.fk_matrix(q), pose_T(pose), 1e-9, 1e-12)
    # also the default reference (zeros) and the 4x4 entry point
    assert np.allclose(k.ik(pose), q, atol=1e-12)
    assert np.allclose(k.ik_matrix(pose_T(pose)), q, atol=1e-12)


def test_ik_first_vector_properties():
    q = k.ik((400, 0, 200, PI, 0, 0), reference=[0] * 6)
    assert np.linalg.norm(k.fk_matrix(q)[:3, 3] - [400, 0, 200]) < 1e-10
    assert abs(q[1] - q[2] + q[4]) < 1e-12


def test_ik_zero_pose_returns_zero_joints():
    q = k.ik((87, 0, 154.2, PI, 0, 0), reference=[0] * 6)
    assert np.allclose(q, 0, atol=1e-9)
    q = k.ik((87, 0, 154.2, -PI, 0, 0), reference=[0] * 6)  # -pi is the same orientation
    assert np.allclose(q, 0, atol=1e-9)


def test_ik_beyond_reach():
    assert k.ik((600, 0, 200, PI, 0, 0)) is None
    assert k.ik((600, 0, 200, PI, 0, 0), limits=None) is None
    assert k.ik_all((600, 0, 200, PI, 0, 0), limits=None) == []
    # just inside / just outside the reach sphere of the wrist centre
    reach = k.L2 + k.L3
    for margin, ok in [(-1e-3, True), (1e-3, False)]:
        z = 243.3 + 61.5 + reach + margin  # tool up, arm straight up
        res = k.ik((0, 0, z, 0, 0, 0), limits=None)
        assert (res is not None) == ok
    # inside the inner dead zone |L3 - L2|
    inner = k.L3 - k.L2
    assert k.ik((0, 0, 243.3 + 61.5 + inner - 1e-3, 0, 0, 0), limits=None) is None
    assert k.ik((0, 0, 243.3 + 61.5 + inner + 1e-3, 0, 0, 0), limits=None) is not None


def test_ik_reachable_but_outside_limits():
    # the manual's xArm 6 IK vector, on Lite 6 geometry (docs/KINEMATICS.md §5)
    xarm6 = (0, 0.081803, -0.641152, 0, 0.559349, 0)
    assert not k.within_limits(xarm6)
    pose = k.fk(xarm6)
    assert np.allclose(pose[:3], [-128, 0, 197], atol=0.5)
    assert rot_angle(rpy_R(*pose[3:]), np.diag([1.0, -1.0, -1.0])) > 1.0  # tilted tool
    free = k.ik_all(pose, limits=None)
    assert len(free) == 8
    assert not any(in_limits(q) for q in free)
    assert k.ik(pose, reference=xarm6) is None
    assert k.ik_all(pose) == []
    assert k.ik(pose, reference=xarm6, limits=None) is not None


# --------------------------------------------------------------------------
# IK round trips


def test_ik_roundtrip_random_seeded():
    rng = np.random.default_rng(2024)
    qs = random_joints(rng, 4000)
    worst_p = worst_r = 0.0
    for q in qs:
        T = k.fk_matrix(q)
        pose = k.fk(q)
        sol = k.ik(pose, reference=q)
        assert sol is not None
        assert in_limits(sol)
        T2 = k.fk_matrix(sol)
        worst_p = max(worst_p, float(np.linalg.norm(T2[:3, 3] - T[:3, 3])))
        worst_r = max(worst_r, rot_angle(T2[:3, :3], T[:3, :3]))
        if well_conditioned(q):
            assert np.allclose(sol, q, atol=1e-6), (q, sol)
    assert worst_p < POS_TOL
    assert worst_r < ROT_TOL


def test_ik_roundtrip_from_zero_seed_and_matrix_entry():
    rng = np.random.default_rng(7)
    for q in random_joints(rng, 1500):
        T = k.fk_matrix(q)
        sol = k.ik_matrix(T)  # q itself is a valid answer, so some answer exists
        assert sol is not None and in_limits(sol)
        assert_same_pose(k.fk_matrix(sol), T)


@settings(max_examples=300, deadline=None)
@given(joint_strategy)
def test_ik_roundtrip_hypothesis(q):
    T = k.fk_matrix(q)
    sol = k.ik(k.fk(q), reference=q)
    assert sol is not None
    assert_same_pose(k.fk_matrix(sol), T)
    sols = k.ik_all(k.fk(q), reference=q)
    assert sols and all(in_limits(s) for s in sols)
    for s in sols:
        assert_same_pose(k.fk_matrix(s), T)


def test_ik_all_enumerates_every_branch():
    rng = np.random.default_rng(99)
    n_checked = 0
    for q in random_joints(rng, 400):
        if not well_conditioned(q):
            continue
        n_checked += 1
        sols = k.ik_all(k.fk(q), reference=q, limits=None)
        assert len(sols) == 8
        # distinct branches
        for i in range(8):
            for j in range(i):
                assert np.max(np.abs(sols[i] - sols[j])) > 1e-6
        # the original joints are one of them, and the nearest one
        assert np.allclose(sols[0], q, atol=1e-6)
        T = k.fk_matrix(q)
        for s in sols:
            assert_same_pose(k.fk_matrix(s), T)
    assert n_checked > 300


def test_ik_all_sorted_and_within_limits():
    pose = (250, -100, 150, PI, 0, -0.5)
    ref = [0.2, 0.1, 0.5, 0.3, 0.2, 0.0]
    sols = k.ik_all(pose, reference=ref)
    assert 1 <= len(sols) <= 8
    d = [float(np.linalg.norm(s - ref)) for s in sols]
    assert d == sorted(d)
    assert all(in_limits(s) for s in sols)
    assert np.allclose(sols[0], k.ik(pose, reference=ref), atol=1e-12)


# --------------------------------------------------------------------------
# branch selection nearest the reference


def brute_force_nearest(branches, ref):
    """Nearest in-limits representative over all branches and 2*pi shifts."""
    best, best_d = None, math.inf
    for b in branches:
        cand = []
        for i in range(6):
            opts = [b[i] + 2 * PI * n for n in range(-3, 4)]
            opts = [v for v in opts if LIMITS[i, 0] - 1e-9 <= v <= LIMITS[i, 1] + 1e-9]
            if not opts:
                break
            cand.append(min(opts, key=lambda v, i=i: abs(v - ref[i])))
        else:
            d = sum((c - r) ** 2 for c, r in zip(cand, ref, strict=True))
            if d < best_d:
                best, best_d = np.array(cand), d
    return best, best_d


def test_branch_selection_matches_brute_force():
    rng = np.random.default_rng(5)
    for q in random_joints(rng, 300):
        pose = k.fk(q)
        ref = random_joints(rng, 1)[0]
        branches = k.ik_all(pose, reference=np.zeros(6), limits=None)
        best, best_d = brute_force_nearest(branches, ref)
        sol = k.ik(pose, reference=ref)
        assert sol is not None and best is not None
        assert in_limits(sol)
        assert float(np.sum((sol - ref) ** 2)) == pytest.approx(best_d, abs=1e-7)
        assert_same_pose(k.fk_matrix(sol), k.fk_matrix(q))


def test_branch_follows_reference_to_flipped_wrist():
    q = np.array([0.3, 0.4, 1.3, 0.5, 0.8, -0.4])
    flipped = np.array([q[0], q[1], q[2], q[3] + PI, -q[4], q[5] + PI])
    assert_same_pose(k.fk_matrix(flipped), k.fk_matrix(q))  # same pose, other branch
    pose = k.fk(q)
    assert np.allclose(k.ik(pose, reference=q + 0.05), q, atol=1e-9)
    assert np.allclose(k.ik(pose, reference=flipped + 0.05), flipped, atol=1e-9)


def test_branch_follows_reference_shoulder_and_elbow():
    pose = (250, -100, 150, PI, 0, -0.5)
    for s in k.ik_all(pose, limits=None):
        if not in_limits(s):
            continue
        got = k.ik(pose, reference=s + 0.03)
        assert np.allclose(got, s, atol=1e-9)


def test_multiturn_wrap_nearest_reference():
    q = np.array([-1.2, 0.4, 1.3, 0.5, 0.8, -0.4])
    pose = k.fk(q)
    ref = np.array([5.0, 0.4, 1.3, -5.5, 0.8, 5.9])
    got = k.ik(pose, reference=ref)
    assert np.allclose(got, q + [2 * PI, 0, 0, -2 * PI, 0, 2 * PI], atol=1e-9)
    # a reference outside the limits still gives an answer inside them
    ref = [9.0, 0.4, 1.3, 0.5, 0.8, -0.4]
    got = k.ik(pose, reference=ref)
    assert np.allclose(got, q + [2 * PI, 0, 0, 0, 0, 0], atol=1e-9)
    assert in_limits(got)
    ref = [9.0, 0.4, 1.3, 0.5, 0.8, -9.0]  # -0.4 - 2 pi would be past the J6 limit
    got = k.ik(pose, reference=ref)
    best, _ = brute_force_nearest(k.ik_all(pose, limits=None), ref)
    assert in_limits(got) and np.allclose(got, best, atol=1e-9)
    assert not np.allclose(got[1:], q[1:], atol=1e-3)  # another branch is nearer
    # without limits J1 may go to 3 turns
    got = k.ik(pose, reference=[-1.2 + 6 * PI, 0.4, 1.3, 0.5, 0.8, -0.4], limits=None)
    assert got[0] == pytest.approx(-1.2 + 6 * PI)


def test_j3_window():
    # q3 slightly negative (allowed down to -3.5 deg) is kept, not moved up by 2*pi
    q = np.array([0.0, -0.1, -0.05, 0.2, 0.3, 0.1])
    got = k.ik(k.fk(q), reference=[0, 0, 5.0, 0.2, 0.3, 0.1])
    assert got is not None and got[2] < 5.236
    if np.allclose(got[1:3], q[1:3], atol=1e-6):
        assert got[2] == pytest.approx(-0.05, abs=1e-9)
    assert not k.within_limits([0, 0, -0.07, 0, 0, 0])
    assert k.within_limits([0, 0, -0.061, 0, 0, 0])


def test_wrist_singularity_keeps_reference_q4():
    pose = (87, 0, 154.2, PI, 0, 0)  # q5 = 0 at zero joints
    got = k.ik(pose, reference=[0, 0, 0, 0.3, 0, 0])
    assert got[3] == pytest.approx(0.3, abs=1e-12)
    assert got[4] == pytest.approx(0.0, abs=1e-12)
    assert got[3] + got[5] == pytest.approx(0.0, abs=1e-12)
    assert_same_pose(k.fk_matrix(got), pose_T(pose), 1e-9, 1e-12)


def test_shoulder_singularity_keeps_reference_q1():
    q2 = 0.5
    x = PI + math.asin(200 * math.sin(q2) / k.L3)
    q3 = x + q2 - (PI / 2 - PHI)  # wrist centre on the J1 axis
    q = np.array([0.0, q2, q3, 0.4, 0.7, 0.2])
    T = k.fk_matrix(q)
    w = T[:3, 3] - 61.5 * T[:3, 2]
    assert math.hypot(w[0], w[1]) < 1e-9
    got = k.ik(k.fk(q), reference=[0.7, q2, q3, 0.4, 0.7, 0.2])
    assert got[0] == pytest.approx(0.7, abs=1e-12)
    assert_same_pose(k.fk_matrix(got), T)
    # tool up, straight above the base
    got = k.ik((0, 0, 504.8, 0, 0, 0), reference=[1.1, 0, 0, 0, 0, 0])
    assert got is not None and got[0] == pytest.approx(1.1, abs=1e-12)
    assert_same_pose(k.fk_matrix(got), pose_T((0, 0, 504.8, 0, 0, 0)))


def test_elbow_stretched():
    q = np.array([0.2, 0.1, PHI + PI / 2, 0.3, 0.6, 0.1])  # q3 = 2.776481
    assert q[2] == pytest.approx(2.776481, abs=1e-6)
    sol = k.ik(k.fk(q), reference=q)
    assert sol is not None
    assert_same_pose(k.fk_matrix(sol), k.fk_matrix(q))
    assert np.allclose(sol, q, atol=1e-6)


def test_reference_with_seven_slots_is_accepted():
    pose = (200, 0, 200, PI, 0, 0)
    assert np.allclose(k.ik(pose, [0] * 7), k.ik(pose, [0] * 6))


# --------------------------------------------------------------------------
# limits helpers


def test_within_limits():
    assert k.within_limits([0] * 6)
    assert k.within_limits(LIMITS[:, 1])
    assert k.within_limits(LIMITS[:, 0])
    assert not k.within_limits(LIMITS[:, 1] + [0, 1e-6, 0, 0, 0, 0])
    assert k.within_limits(LIMITS[:, 1] + [0, 1e-6, 0, 0, 0, 0], tol=1e-5)
    assert not k.within_limits([0, 0, 0, 0, 2.2, 0])
    assert k.within_limits([0, 0, 0, 0, 2.2, 0], limits=None)


def test_wrap_to_limits():
    got = k.wrap_to_limits([7.0, 0, 0, -7.0, 0, 0.1], reference=[0, 0, 0, 0, 0, -6.0])
    assert np.allclose(got, [7.0 - 2 * PI, 0, 0, 2 * PI - 7.0, 0, 0.1 - 2 * PI])
    got = k.wrap_to_limits([0, 0, 0, 0, 0, 0.1], reference=[0, 0, 0, 0, 0, 6.0])
    assert got[5] == pytest.approx(0.1)  # 0.1 + 2 pi is past the limit
    assert k.wrap_to_limits([0, 3.0, 0, 0, 0, 0]) is None  # J2 has no representative
    # J3 window -3.5 .. 300 deg: -2.28 only fits as 4.0, -0.5 fits nowhere
    assert k.wrap_to_limits([0, 0, 4.0 - 2 * PI, 0, 0, 0])[2] == pytest.approx(4.0)
    assert k.wrap_to_limits([0, 0, -0.5, 0, 0, 0]) is None
    assert np.allclose(k.wrap_to_limits([0, 0, 2 * PI - 0.03, 0, 0, 0])[2], -0.03)


def test_joint_step_ok():
    dt = 0.01
    assert k.joint_step_ok([0] * 6, [PI * dt * 0.99] + [0] * 5, dt)
    assert not k.joint_step_ok([0] * 6, [0, 0, 0, 0, 0, -PI * dt * 1.01], dt)
    assert k.joint_step_ok([0] * 6, [0.05] * 6, dt, vmax=10)
