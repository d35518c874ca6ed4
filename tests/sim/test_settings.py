"""Settings registers that only store a value: what each stores, and what it refuses."""

from __future__ import annotations

import pytest

from .wire import Wire

FLAGS = [("set_fence_on", "fence_on"), ("set_collis_reb", "collision_rebound"),
         ("set_allow_approx_motion", "allow_approx_motion"), ("set_self_collis_check", "self_collision"),
         ("set_simulation_robot", "simulation_robot"), ("set_cartv_continue", "cartv_continuous")]


@pytest.mark.parametrize("register, setting", FLAGS)
def test_each_flag_register_stores_its_own_flag(register, setting):
    w = Wire()
    others = {s: getattr(w.ctl.s.settings, s) for _, s in FLAGS if s != setting}
    for on in (1, 0, 7):
        assert not w.raw(register, {"on": on}).has_warning
        assert getattr(w.ctl.s.settings, setting) == (1 if on else 0)
    assert {s: getattr(w.ctl.s.settings, s) for s in others} == others


LIMITS = [("set_tcp_jerk", "tcp_jerk", "jerk", None), ("set_tcp_maxacc", "tcp_maxacc", "acc", 50000.0),
          ("set_joint_jerk", "joint_jerk", "jerk", None), ("set_joint_maxacc", "joint_maxacc", "acc", 20.0)]


@pytest.mark.parametrize("register, setting, key, cap", LIMITS)
def test_each_limit_register_stores_a_non_negative_value_capped(register, setting, key, cap):
    w = Wire()
    assert not w.raw(register, {key: 12.5}).has_warning
    assert getattr(w.ctl.s.settings, setting) == 12.5
    assert not w.raw(register, {key: 1e9}).has_warning
    assert getattr(w.ctl.s.settings, setting) == (cap if cap is not None else pytest.approx(1e9))
    assert w.raw(register, {key: -1.0}).has_warning
    assert w("get_error")["warn_code"] == 12
    assert getattr(w.ctl.s.settings, setting) == (cap if cap is not None else pytest.approx(1e9))
