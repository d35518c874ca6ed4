"""Tests for lite6cli.kinematics against docs/KINEMATICS.md.

Reference helpers here (elementary rotations, the literal DH chains, the
rotation-angle metric) are written independently of the module under test.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lite6cli import kinematics as k

PI = math.pi
LIMITS = np.array(
    [
        [-2 * PI, 2 * PI],
        [-math.radians(150), math.radians(150)],
        [-math.radians(3.5), math.radians(300)],
        [-2 * PI, 2 * PI],
        [-math.radians(124), math.radians(124)],
        [-2 * PI, 2 * PI],
    ]
)
POS_TOL = 1e-6  # mm
ROT_TOL = 1e-9  # rad
PHI = math.atan2(227.6, 87.0)


# --------------------------------------------------------------------------
# independent reference helpers


def Rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def Ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def Rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def hom(R=None, p=(0, 0, 0)):
    T = np.eye(4)
    if R is not None:
        T[:3, :3] = R
    T[:3, 3] = p
    return T


def rpy_R(roll, pitch, yaw):
    return Rz(yaw) @ Ry(pitch) @ Rx(roll)


def rot_angle(Ra, Rb):
    """Angle of Ra @ Rb.T from its skew part and trace (good near 0)."""
    M = np.asarray(Ra) @ np.asarray(Rb).T
    v = np.array([M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]])
    return math.atan2(0.5 * np.linalg.norm(v), 0.5 * (np.trace(M) - 1.0))


MDH = [  # alpha_{i-1}, a_{i-1}, d_i, theta_off_i  (docs/KINEMATICS.md §2 table)
    (0.0, 0.0, 243.3, 0.0),
    (-PI / 2, 0.0, 0.0, -PI / 2),
    (PI, 200.0, 0.0, -PI / 2),
    (PI / 2, 87.0, 227.6, 0.0),
    (PI / 2, 0.0, 0.0, 0.0),
    (-PI / 2, 0.0, 61.5, 0.0),
]
SDH = [  # theta_off, d, alpha, a  (vendor's standard DH, §2)
    (0.0, 243.3, -PI / 2, 0.0),
    (-PI / 2, 0.0, PI, 200.0),
    (-PI / 2, 0.0, PI / 2, 87.0),
    (0.0, 227.6, PI / 2, 0.0),
    (0.0, 0.0, -PI / 2, 0.0),
    (0.0, 61.5, 0.0, 0.0),
]


def mdh_chain(q):
    T = np.eye(4)
    for (alpha, a, d, off), qi in zip(MDH, q, strict=True):
        T = T @ hom(Rx(alpha)) @ hom(p=(a, 0, 0)) @ hom(Rz(qi + off)) @ hom(p=(0, 0, d))
    return T


def sdh_chain(q):
    T = np.eye(4)
    for (off, d, alpha, a), qi in zip(SDH, q, strict=True):
        T = T @ hom(Rz(qi + off)) @ hom(p=(0, 0, d)) @ hom(p=(a, 0, 0)) @ hom(Rx(alpha))
    return T


def pose_T(pose):
    return hom(rpy_R(*pose[3:]), pose[:3])


def assert_same_pose(Ta, Tb, pos_tol=POS_TOL, rot_tol=ROT_TOL):
    Ta, Tb = np.asarray(Ta), np.asarray(Tb)
    dp = float(np.linalg.norm(Ta[:3, 3] - Tb[:3, 3]))
    da = rot_angle(Ta[:3, :3], Tb[:3, :3])
    assert dp <= pos_tol, f"position differs by {dp} mm"
    assert da <= rot_tol, f"rotation differs by {da} rad"


def in_limits(q, tol=1e-9):
    q = np.asarray(q)
    return bool(np.all(q >= LIMITS[:, 0] - tol) and np.all(q <= LIMITS[:, 1] + tol))


def random_joints(rng, n):
    return rng.uniform(LIMITS[:, 0], LIMITS[:, 1], size=(n, 6))


def well_conditioned(q):
    """Away from the wrist, elbow and shoulder singularities."""
    r = 200 * math.sin(q[1]) + 87 * math.cos(q[2] - q[1]) + 227.6 * math.sin(q[2] - q[1])
    return (abs(math.sin(q[4])) > 1e-3 and abs(math.cos(q[2] - PHI)) > 1e-3
            and abs(r) > 1.0)


joint_strategy = st.tuples(
    *[st.floats(float(lo), float(hi), allow_nan=False) for lo, hi in LIMITS]
)
angle = st.floats(-PI, PI, allow_nan=False)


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


# --------------------------------------------------------------------------
# orientation conversions


@settings(max_examples=300, deadline=None)
@given(angle, st.floats(-PI / 2, PI / 2), angle)
def test_rpy_matrix_roundtrip(roll, pitch, yaw):
    R = k.rpy_to_matrix(roll, pitch, yaw)
    assert np.allclose(R, rpy_R(roll, pitch, yaw), atol=1e-15)
    r2, p2, y2 = k.matrix_to_rpy(R)
    assert -PI <= r2 <= PI and -PI / 2 <= p2 <= PI / 2 and -PI <= y2 <= PI
    assert rot_angle(rpy_R(r2, p2, y2), R) < 1e-12


def test_matrix_to_rpy_regular_values():
    assert np.allclose(k.matrix_to_rpy(rpy_R(0.3, -0.4, 2.0)), (0.3, -0.4, 2.0), atol=1e-14)
    assert np.allclose(k.matrix_to_rpy(rpy_R(-2.9, 1.2, -3.0)), (-2.9, 1.2, -3.0), atol=1e-14)


def test_gimbal_lock_rule():
    r, p, y = k.matrix_to_rpy(rpy_R(0.3, PI / 2, 0.5))
    assert (r, p) == (0.0, pytest.approx(PI / 2, abs=1e-15))
    assert y == pytest.approx(0.2, abs=1e-12)  # only yaw - roll is defined
    r, p, y = k.matrix_to_rpy(rpy_R(0.3, -PI / 2, 0.5))
    assert (r, p) == (0.0, pytest.approx(-PI / 2, abs=1e-15))
    assert y == pytest.approx(0.8, abs=1e-12)  # yaw + roll
    for eps in (1e-6, 1e-9, 1e-11):  # near the lock the reconstruction stays exact
        R = rpy_R(1.0, PI / 2 - eps, -2.0)
        assert rot_angle(rpy_R(*k.matrix_to_rpy(R)), R) < 1e-13


def test_axis_angle_known_values():
    assert np.allclose(k.axis_angle_to_matrix(0, 0, PI / 2), Rz(PI / 2), atol=1e-15)
    assert np.allclose(k.axis_angle_to_matrix(PI, 0, 0), np.diag([1.0, -1.0, -1.0]), atol=1e-15)
    assert np.allclose(k.axis_angle_to_matrix(0, 0, 0), np.eye(3))
    rv = k.rpy_to_axis_angle(PI, 0, 0)
    assert abs(abs(rv[0]) - PI) < 1e-12 and abs(rv[1]) < 1e-12 and abs(rv[2]) < 1e-12
    assert np.allclose(k.axis_angle_to_rpy(0, 0, 0.5), (0, 0, 0.5), atol=1e-15)
    assert np.allclose(k.matrix_to_axis_angle(Ry(-0.7)), (0, -0.7, 0), atol=1e-15)
    assert np.allclose(k.matrix_to_axis_angle(np.eye(3)), (0, 0, 0))


def rodrigues(v):
    th = float(np.linalg.norm(v))
    if th == 0:
        return np.eye(3)
    x, y, z = np.asarray(v) / th
    K = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    return np.eye(3) + math.sin(th) * K + (1 - math.cos(th)) * (K @ K)


@settings(max_examples=300, deadline=None)
@given(st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1)),
       st.one_of(st.floats(0, PI), st.floats(PI - 1e-7, PI), st.floats(0, 1e-7)))
def test_axis_angle_roundtrip(direction, theta):
    d = np.array(direction)
    if np.linalg.norm(d) < 1e-3:
        d = np.array([0.0, 0.0, 1.0])
    v = d / np.linalg.norm(d) * theta
    R = k.axis_angle_to_matrix(*v)
    assert np.allclose(R, rodrigues(v), atol=1e-14)
    back = np.array(k.matrix_to_axis_angle(R))
    assert np.linalg.norm(back) <= PI + 1e-12
    assert rot_angle(rodrigues(back), R) < 1e-12
    if theta < PI - 1e-6:
        assert np.allclose(back, v, atol=1e-9)
    rpy = k.axis_angle_to_rpy(*v)
    assert rot_angle(rpy_R(*rpy), R) < 1e-12
    assert rot_angle(rodrigues(k.rpy_to_axis_angle(*rpy)), R) < 1e-12


def test_quaternion_helpers():
    q = k.matrix_to_quat(Rz(0.8))
    assert np.allclose(q, (math.cos(0.4), 0, 0, math.sin(0.4)), atol=1e-15)
    assert np.allclose(k.quat_to_matrix(q), Rz(0.8), atol=1e-15)
    mid = k.quat_slerp(k.matrix_to_quat(Rz(0.2)), k.matrix_to_quat(Rz(1.0)), 0.25)
    assert np.allclose(k.quat_to_matrix(mid), Rz(0.4), atol=1e-14)
    # shorter arc: yaw 170 deg to -170 deg passes through 180, not 0
    a, b = k.matrix_to_quat(Rz(math.radians(170))), k.matrix_to_quat(Rz(math.radians(-170)))
    mid = k.quat_slerp(a, b, 0.5)
    assert rot_angle(k.quat_to_matrix(mid), Rz(PI)) < 1e-12


def test_rotation_angle():
    assert k.rotation_angle(Rz(0.3), Rz(0.3)) == 0.0
    assert k.rotation_angle(Rz(1e-10), np.eye(3)) == pytest.approx(1e-10, rel=1e-6)
    assert k.rotation_angle(Rx(PI), np.eye(3)) == pytest.approx(PI)
    assert k.rotation_angle(Ry(0.5) @ Rx(0.2), Ry(0.5)) == pytest.approx(0.2)


def test_pose_matrix_roundtrip():
    pose = (12.0, -30.5, 400.0, 0.3, -1.1, 2.5)
    T = k.pose_to_matrix(pose)
    assert np.allclose(T, pose_T(pose), atol=1e-15)
    assert np.allclose(k.matrix_to_pose(T), pose, atol=1e-12)
    with pytest.raises(ValueError):
        k.matrix_to_pose(np.eye(3))


# --------------------------------------------------------------------------
# motion: trapezoid


@pytest.mark.parametrize(
    ("d", "v", "a", "expected"),
    [
        (10.0, 2.0, 1.0, 10 / 2 + 2 / 1),  # cruise reached
        (4.0, 2.0, 1.0, 4.0),  # exactly touches vmax: both formulas agree
        (1.0, 2.0, 1.0, 2.0),  # triangle: 2 * sqrt(1/1)
        (0.5, 100.0, 2000.0, 2 * math.sqrt(0.5 / 2000)),
        (300.0, 100.0, 2000.0, 3.0 + 0.05),
        (-10.0, 2.0, 1.0, 7.0),
        (0.0, 1.0, 1.0, 0.0),
    ],
)
def test_trapezoid_duration_values(d, v, a, expected):
    assert k.trapezoid_duration(d, v, a) == pytest.approx(expected, rel=1e-12, abs=1e-15)


def profile_samples(prof, n=4001):
    t = np.linspace(0, prof.duration, n)
    x = np.array([prof.position(ti) for ti in t])
    return t, x


@settings(max_examples=200, deadline=None)
@given(st.floats(1e-3, 1e4), st.floats(1e-2, 1e3), st.floats(1e-2, 1e5))
def test_trapezoid_profile_properties(d, v, a):
    prof = k.Trapezoid(d, v, a)
    T = prof.duration
    expected = d / v + v / a if d >= v * v / a else 2 * math.sqrt(d / a)
    assert T == pytest.approx(expected, rel=1e-9)
    assert prof.position(0.0) == 0.0
    assert prof.position(T) == d and prof.position(T + 1.0) == d
    assert prof.position(T / 2) == pytest.approx(d / 2, rel=1e-9)
    assert prof.v_peak <= v * (1 + 1e-12)
    if d < v * v / a:
        assert prof.v_peak == pytest.approx(math.sqrt(a * d), rel=1e-9)
        assert prof.t_cruise == 0.0
    t, x = profile_samples(prof, 801)
    assert np.all(np.diff(x) >= -1e-9 * d)
    dt = t[1] - t[0]
    speeds = np.diff(x) / dt
    assert speeds.max() <= v * (1 + 1e-6)
    vel = np.array([prof.velocity(ti) for ti in t])
    assert vel.max() <= v * (1 + 1e-12) and vel.min() >= 0
    assert np.all(np.abs(np.diff(vel)) <= a * dt * (1 + 1e-6) + 1e-12)


def test_trapezoid_negative_and_shape():
    prof = k.Trapezoid(-10.0, 2.0, 1.0)
    assert prof.t_acc == pytest.approx(2.0) and prof.t_cruise == pytest.approx(3.0)
    assert prof.position(1.0) == pytest.approx(-0.5)  # -a t^2 / 2
    assert prof.position(3.0) == pytest.approx(-(2.0 + 2.0))  # accel 2 + cruise 1 s
    assert prof.velocity(3.0) == pytest.approx(-2.0)
    assert prof.position(6.0) == pytest.approx(-(10 - 0.5))
    assert prof.position(7.0) == -10.0


def test_trapezoid_rejects_bad_limits():
    for v, a in [(0.0, 1.0), (1.0, 0.0), (-1.0, 1.0)]:
        with pytest.raises(ValueError):
            k.Trapezoid(1.0, v, a)


# --------------------------------------------------------------------------
# motion: synchronised joint moves


def test_joint_move_synchronised():
    start = np.array([0.0, 0.1, 0.5, -1.0, 0.3, 2.0])
    goal = np.array([1.5, -0.3, 0.5, 0.0, 0.9, -1.0])
    vmax, amax = 1.0, 4.0
    mv = k.JointMove(start, goal, vmax, amax)
    delta = goal - start
    lead = np.max(np.abs(delta))  # 3.0 (J6)
    # closed form of §7: v_s = v/|d|max, a_s = a/|d|max
    v_s, a_s = vmax / lead, amax / lead
    assert 1 >= v_s**2 / a_s
    assert mv.duration == pytest.approx(1 / v_s + v_s / a_s, rel=1e-12)
    assert mv.duration == pytest.approx(k.trapezoid_duration(lead, vmax, amax), rel=1e-12)
    moving = delta != 0
    T = mv.duration
    for t in np.linspace(0.0, T, 57):
        q = mv.at(t)
        frac = (q[moving] - start[moving]) / delta[moving]
        assert np.allclose(frac, frac[0], atol=1e-12)  # straight line in joint space
        assert q[~moving] == pytest.approx(start[~moving])
        vel = mv.velocity(t)
        assert np.all(np.abs(vel) <= vmax * (1 + 1e-12))
    assert np.allclose(mv.at(T), goal, atol=0)
    assert np.allclose(mv.at(T + 5), goal, atol=0)
    before = mv.at(T - 1e-3)
    assert np.all(np.abs(before[moving] - goal[moving]) > 0)  # nobody arrives early
    assert np.allclose(mv.at(0.0), start)
    # the lead joint actually reaches the speed limit
    assert np.max(np.abs(mv.velocity(T / 2))) == pytest.approx(vmax, rel=1e-12)


def test_joint_move_triangle_and_speed_cap():
    start, goal = np.zeros(6), np.array([0.1, 0.05, 0, 0, 0, 0])
    mv = k.JointMove(start, goal, 3.0, 1.0)
    v_s, a_s = 3.0 / 0.1, 1.0 / 0.1
    assert v_s**2 / a_s > 1
    assert mv.duration == pytest.approx(2 * math.sqrt(1 / a_s), rel=1e-12)
    assert np.max(np.abs(mv.velocity(mv.duration / 2))) == pytest.approx(0.1 * math.sqrt(a_s))
    long_goal = np.array([6.0, 0, 0, 0, 0, 0])
    capped = k.JointMove(start, long_goal, 10.0, 20.0)
    assert capped.duration == pytest.approx(k.trapezoid_duration(6.0, PI, 20.0))
    uncapped = k.JointMove(start, long_goal, 10.0, 20.0, speed_cap=math.inf)
    assert uncapped.duration < capped.duration


def test_joint_move_per_joint_limits_pick_the_leader():
    start = np.zeros(6)
    goal = np.array([2.0, 1.0, 0, 0, 0, 0])
    mv = k.JointMove(start, goal, [2.0, 0.25, 1, 1, 1, 1], 10.0)
    # J2 is the bottleneck: 1 rad at 0.25 rad/s vs 2 rad at 2 rad/s
    assert mv.duration == pytest.approx(k.trapezoid_duration(1.0, 0.25, 10.0 * 0.5), rel=1e-12)
    assert np.max(np.abs(mv.velocity(mv.duration / 2))[1]) == pytest.approx(0.25)


def test_joint_move_no_motion():
    mv = k.JointMove([0.1] * 6, [0.1] * 6, 1.0, 1.0)
    assert mv.duration == 0.0
    assert np.allclose(mv.at(0.0), [0.1] * 6)
    assert np.allclose(mv.at(1.0), [0.1] * 6)


# --------------------------------------------------------------------------
# motion: straight-line Cartesian moves


def test_cartesian_line_stays_on_line_and_slerps():
    a = np.array([250.0, -100.0, 150.0, PI, 0.0, -0.5])
    b = np.array([300.0, 120.0, 260.0, 2.8, 0.4, 0.7])
    line = k.CartesianLine(a, b)
    Ra, Rb = rpy_R(*a[3:]), rpy_R(*b[3:])
    theta = rot_angle(Rb, Ra)
    assert line.angle == pytest.approx(theta, abs=1e-12)
    assert line.length == pytest.approx(float(np.linalg.norm(b[:3] - a[:3])))
    u = (b[:3] - a[:3]) / np.linalg.norm(b[:3] - a[:3])
    for s in np.linspace(0, 1, 41):
        p = line.pose_at(s)
        off = p[:3] - a[:3]
        assert np.linalg.norm(off - np.dot(off, u) * u) < 1e-9  # on the line
        assert np.dot(off, u) == pytest.approx(s * line.length, abs=1e-9)
        R = rpy_R(*p[3:])
        assert rot_angle(R, Ra) == pytest.approx(s * theta, abs=1e-9)
        assert rot_angle(Rb, R) == pytest.approx((1 - s) * theta, abs=1e-9)
        assert_same_pose(line.matrix_at(s), pose_T(p), 1e-9, 1e-12)
    assert_same_pose(pose_T(line.pose_at(0)), pose_T(a), 1e-12, 1e-12)
    assert_same_pose(pose_T(line.pose_at(1)), pose_T(b), 1e-12, 1e-12)
    assert np.allclose(line.pose_at(2.0), line.pose_at(1.0))  # clamped


@pytest.mark.parametrize("theta", [0.2, 1e-3, 1e-6])
def test_cartesian_line_small_rotation_is_uniform(theta):
    a = (300.0, 0.0, 200.0, PI, 0.0, 0.3)
    b = (300.0, 0.0, 200.0, PI, 0.0, 0.3 + theta)
    line = k.CartesianLine(a, b)
    for s in (0.1, 0.25, 0.5, 0.9):
        R = rpy_R(*line.pose_at(s)[3:])
        assert rot_angle(R, rpy_R(*a[3:])) == pytest.approx(s * theta, rel=1e-7, abs=1e-13)


def test_cartesian_line_shorter_arc():
    a = (300, 0, 200, PI, 0, math.radians(170))
    b = (300, 0, 200, PI, 0, math.radians(-170))
    line = k.CartesianLine(a, b)
    assert line.angle == pytest.approx(math.radians(20))
    mid = line.pose_at(0.5)
    assert rot_angle(rpy_R(*mid[3:]), rpy_R(PI, 0, PI)) < 1e-12


def test_line_move_durations():
    a = (250.0, 0.0, 200.0, PI, 0.0, 0.0)
    b = (250.0, 100.0, 200.0, PI, 0.0, 0.0)
    mv = k.LineMove(a, b, speed=50.0, acc=1000.0)
    assert mv.duration == pytest.approx(k.trapezoid_duration(100.0, 50.0, 1000.0), rel=1e-12)
    fast = k.LineMove(a, b, speed=2000.0, acc=50000.0)  # capped at 500 mm/s
    assert fast.duration == pytest.approx(100.0 / 500.0 + 500.0 / 50000.0, rel=1e-12)
    assert fast.duration > k.trapezoid_duration(100.0, 2000.0, 50000.0)
    # rotation-dominated: 1 mm and 1 rad
    c = (250.0, 1.0, 200.0, PI, 0.0, 1.0)
    rot = k.LineMove(a, c, speed=100.0, acc=1000.0)
    v_s, a_s = min(100.0 / 1.0, k.MAX_JOINT_SPEED / 1.0), min(1000.0, k.MAX_JOINT_ACC / 1.0)
    assert rot.duration == pytest.approx(1 / v_s + v_s / a_s, rel=1e-9)
    assert rot.duration > k.trapezoid_duration(1.0, 100.0, 1000.0)
    still = k.LineMove(a, a, speed=100.0, acc=1000.0)
    assert still.duration == 0.0
    assert np.allclose(mv.pose_at_time(0.0)[:3], a[:3])
    assert np.allclose(mv.pose_at_time(mv.duration)[:3], b[:3])
    assert mv.pose_at_time(mv.duration / 2)[1] == pytest.approx(50.0)


def test_line_move_tracked_by_seeded_ik():
    """§7 steps 1-4: IK each tick seeded with the previous joints."""
    q0 = np.array(k.ik((200, -150, 250, PI, 0, -0.3)))
    start = k.fk(q0)
    goal = (320.0, 120.0, 180.0, 2.9, 0.3, 0.4)
    mv = k.LineMove(start, goal, speed=200.0, acc=2000.0)
    dt = 0.01
    q = q0
    ticks = int(math.ceil(mv.duration / dt))
    for i in range(1, ticks + 1):
        t = min(i * dt, mv.duration)
        s = mv.fraction(t)
        nxt = mv.line.ik_at(s, reference=q)
        assert nxt is not None
        assert k.joint_step_ok(q, nxt, dt)
        assert_same_pose(k.fk_matrix(nxt), mv.line.matrix_at(s))
        q = nxt
    assert_same_pose(k.fk_matrix(q), pose_T(goal))


def test_line_through_unreachable_region_fails():
    a = (300.0, 0.0, 200.0, PI, 0.0, 0.0)
    b = (700.0, 0.0, 200.0, PI, 0.0, 0.0)  # beyond reach
    line = k.CartesianLine(a, b)
    q = k.ik(a)
    assert line.ik_at(0.0, q) is not None
    assert line.ik_at(1.0, q) is None


def test_circle_through_three_points_and_arc_percent():
    c = k.circle_through((10.0, 0.0, 5.0), (0.0, 10.0, 5.0), (-10.0, 0.0, 5.0))
    assert c is not None and c.radius == pytest.approx(10.0) and np.allclose(c.center, (0, 0, 5))
    assert c.angle_of((0.0, 10.0, 5.0)) == pytest.approx(math.pi / 2)
    assert np.allclose(c.point(math.pi), (-10.0, 0.0, 5.0))
    assert k.arc_percent((10.0, 0.0, 5.0), (0.0, 10.0, 5.0), (-10.0, 0.0, 5.0)) == pytest.approx(50.0)
    assert k.arc_percent((10.0, 0.0, 5.0), (0.0, 10.0, 5.0), (0.0, -10.0, 5.0)) == pytest.approx(75.0)
    assert k.circle_through((0, 0, 0), (1, 1, 1), (2, 2, 2)) is None
