"""State queries: pose, joints, kinematics, limit checks, reduced-mode state, torques."""

from __future__ import annotations

from ... import kinematics as kin
from ..dispatch import Warn, handles


@handles("get_tcp_pose")
def get_tcp_pose(ctl, p, call):
    return {"pose": tuple(ctl.tcp_pose())}


@handles("get_tcp_pose_aa")
def get_tcp_pose_aa(ctl, p, call):
    pose = ctl.tcp_pose()
    return {"pose_aa": (*pose[:3], *kin.rpy_to_axis_angle(*pose[3:6]))}


@handles("get_joint_pos")
def get_joint_pos(ctl, p, call):
    joints = (*ctl.s.joints, 0.0)
    if "num" not in p:
        return {"joints": joints}
    num = p["num"] & 0x0F
    if not 1 <= num <= 3:
        raise Warn(12, "num is 1 (positions), 2 (+velocities) or 3 (+efforts)")
    values = list(joints)
    if num >= 2:
        values += [*ctl.velocity, 0.0]
    if num >= 3:
        values += [*_torques(ctl), 0.0]
    return {"values": tuple(values)}


def _torques(ctl) -> list[float]:
    """Gravity torques of a simple model: arm mass on J2/J3, payload at the TCP (N*m)."""
    from .. import reports

    return reports.gravity_torques(ctl)


@handles("get_joint_tau")
def get_joint_tau(ctl, p, call):
    return {"torques": (*_torques(ctl), 0.0)}


@handles("get_ik")
def get_ik(ctl, p, call):
    ref = p.get("ref_joints")
    limited = p.get("limited", 1)
    target = ctl.to_base(list(p["pose"]))
    q = kin.ik(target, reference=list(ref[:6]) if ref else ctl.joints,
               tcp_offset=ctl.s.settings.tcp_offset, limits=ctl.joint_limits() if limited else None)
    if q is None:
        raise Warn(14, "pose has no IK solution", {"joints": (0.0,) * 7})
    return {"joints": (*map(float, q), 0.0)}


@handles("get_fk")
def get_fk(ctl, p, call):
    pose = kin.fk(list(p["joints"][:6]), ctl.s.settings.tcp_offset)
    return {"pose": tuple(ctl.to_user(list(pose)))}


@handles("is_joint_limit")
def is_joint_limit(ctl, p, call):
    q = list(p["joints"][:6])
    inside = all(lo - 1e-6 <= v <= hi + 1e-6 for v, (lo, hi) in zip(q, ctl.joint_limits()))
    return {"out_of_limit": 0 if inside else 1}


@handles("is_tcp_limit")
def is_tcp_limit(ctl, p, call):
    pose = list(p["pose"])
    st = ctl.s.settings
    outside = ctl.ik_base(ctl.to_base(pose)) is None
    if st.reduced_mode or st.fence_on:
        xmax, xmin, ymax, ymin, zmax, zmin = st.reduced_boundary
        x, y, z = pose[:3]
        outside = outside or not (xmin <= x <= xmax and ymin <= y <= ymax and zmin <= z <= zmax)
    return {"out_of_limit": 1 if outside else 0}


@handles("get_reduced_mode")
def get_reduced_mode(ctl, p, call):
    return {"on": ctl.s.settings.reduced_mode}


@handles("get_reduced_state")
def get_reduced_state(ctl, p, call):
    st = ctl.s.settings
    ranges = st.reduced_joint_ranges or tuple(v for lo_hi in kin.JOINT_LIMITS for v in lo_hi) + (0.0, 0.0)
    return {
        "reduced_on": st.reduced_mode, "tcp_boundary": tuple(int(v) for v in st.reduced_boundary),
        "max_tcp_speed": st.reduced_tcp_speed, "max_joint_speed": st.reduced_joint_speed,
        "joint_ranges": tuple((tuple(ranges) + (0.0,) * 14)[:14]), "fence_on": st.fence_on,
        "collision_rebound_on": st.collision_rebound,
    }


@handles("cal_pose_offset")
def cal_pose_offset(ctl, p, call):
    import numpy as np

    def matrix(pose, kind):
        if kind == 1:
            return kin.pose_to_matrix([*pose[:3], *kin.axis_angle_to_rpy(*pose[3:6])])
        return kin.pose_to_matrix(pose)

    T1 = matrix(list(p["pose1"]), p["orient_type_in"])
    T2 = matrix(list(p["pose2"]), p["orient_type_in"])
    # position difference in the base frame (the manual's example: -100 in z), rotation R1^T R2
    T = np.eye(4)
    T[:3, :3] = T1[:3, :3].T @ T2[:3, :3]
    T[:3, 3] = T2[:3, 3] - T1[:3, 3]
    rel = kin.matrix_to_pose(T)
    if p["orient_type_out"] == 1:
        rel = [*rel[:3], *kin.rpy_to_axis_angle(*rel[3:6])]
    return {"offset": tuple(float(v) for v in rel)}
