"""Reference helpers for the kinematics tests, written independently of lite6cli.kinematics.

Elementary rotations, the literal DH chains (docs/KINEMATICS.md §2), the rotation-angle metric,
the joint limits as the protocol table states them, and hypothesis strategies over them.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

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
