"""The status bar and the prompt, live from the report stream; the connection held and re-established."""

from __future__ import annotations

import time

from lite6cli.repl.statusbar import StatusModel, StatusPoller, prompt, toolbar

from .conftest import Shell


def text(fragments) -> str:
    return "".join(t for _style, t in fragments)


def styled(fragments, style: str) -> str:
    return "".join(t for s, t in fragments if s == style)


def test_the_bar_shows_state_mode_joints_and_io_after_a_move(shell):
    model = StatusModel(target="sim://default")
    poller = StatusPoller(shell.session, model)
    shell("enable")
    shell("move joint 30 0 30 0 30 0 --speed 120")
    shell("gripper open")
    poller.refresh_now()
    bar = text(toolbar(model))
    assert "sim://default" in bar and "state 2 standby" in bar and "mode 0 position" in bar
    assert "J (deg) 30.0 0.0 30.0 0.0 30.0 0.0" in bar
    assert "gripper open" in bar and "err 0" in bar
    model.show_pose = True  # F3
    assert "pose (mm,deg)" in text(toolbar(model))
    assert "J (rad) 0.524 0.000 0.524" in text(toolbar(StatusModel(**{**model.__dict__, "show_pose": False}),
                                                       radians=True))
    assert text(prompt(model)) == "sim://default standby> "


def test_errors_and_warnings_are_highlighted(shell):
    model = StatusModel(target="sim://default")
    poller = StatusPoller(shell.session, model)
    shell("enable")
    shell.session.link.current_arm().conn.transport.simulator.controller.fault(1)  # the emergency stop
    poller.refresh_now()
    bar = toolbar(model)
    assert "ERROR 1 estop-button" in styled(bar, "class:toolbar.error")
    assert styled(prompt(model), "class:prompt.error") == "error 1"
    model.warning, model.error = 14, 0
    assert "WARN 14" in styled(toolbar(model), "class:toolbar.warning")


def test_recording_teach_mode_and_a_lost_connection_show(shell):
    model = StatusModel(target="sim://default", connected=True, state=2, mode=2, joints=(0.0,) * 6)
    bar = toolbar(model, recording="job.yaml", json=True)
    assert "REC job.yaml" in styled(bar, "class:toolbar.error")
    assert "mode 2 teach" in styled(bar, "class:toolbar.warning")
    lost = StatusModel(target="tcp://127.0.0.1:1", connected=False, problem="connection lost: reconnecting")
    assert "connection lost" in styled(toolbar(lost), "class:toolbar.error")
    assert text(prompt(lost)) == "tcp://127.0.0.1:1 offline> "


def test_the_poller_runs_only_while_resumed(shell):
    model = StatusModel(target="sim://default")
    poller = StatusPoller(shell.session, model, interval=0.02)
    shell("enable")
    poller.start()
    try:
        poller.resume()
        time.sleep(0.2)
        assert model.state == 2
        poller.pause()
        seen = model.updated
        time.sleep(0.15)
        assert model.updated == seen  # paused: no traffic while a command runs
    finally:
        poller.stop()


def test_a_served_controller_feeds_the_bar_from_its_report_stream(environ, served):
    s = Shell({**environ}, robot=served.target)
    model = StatusModel(target=served.target)
    poller = StatusPoller(s.session, model, interval=0.05)
    assert s("enable") == 0 and s("move joint 20 0 0 0 0 0 --speed 120") == 0
    poller.start()
    poller.resume()
    try:
        deadline = time.monotonic() + 5
        while time.monotonic() < deadline and not (model.joints and abs(model.joints[0] - 0.349) < 0.01):
            time.sleep(0.05)
        assert "J (deg) 20.0" in text(toolbar(model))
    finally:
        poller.stop()
        s.close()


def test_a_dropped_connection_is_re_established_with_a_message(environ, served):
    s = Shell({**environ}, robot=served.target)
    assert s("enable") == 0
    first = s.session.link.current_arm()
    served.call(lambda ctl: setattr(ctl.faults, "drop_requested", True))
    time.sleep(0.2)  # the server drops its control clients on its next tick
    code = s("state")
    assert code in (0, 3)
    if code == 3:  # the line met the dropped link: the shell reconnected right after
        assert "lost" in s.err and f"reconnected to {served.target}" in s.err
    assert s("state") == 0
    assert s.session.link.current_arm() is not first
    s.close()


def test_the_poller_notices_a_drop_and_reconnects(environ, served):
    s = Shell({**environ}, robot=served.target, interactive=True)
    assert s("enable") == 0
    first = s.session.link.current_arm()
    model = StatusModel(target=served.target)
    poller = StatusPoller(s.session, model, interval=0.05)
    poller.start()
    poller.resume()
    try:
        served.call(lambda ctl: setattr(ctl.faults, "drop_requested", True))
        deadline = time.monotonic() + 8
        while time.monotonic() < deadline and "reconnected" not in s.err:
            time.sleep(0.05)
        assert f"connection to {served.target} lost" in s.err and f"reconnected to {served.target}" in s.err
    finally:
        poller.stop()
    assert s.session.link.current_arm() is not first and s("state") == 0
    s.close()


def test_a_target_that_is_down_at_start_is_not_fatal(environ):
    s = Shell(environ, robot="tcp://127.0.0.1:1")
    assert s.session.connect() is None
    assert "the shell starts anyway" in s.err
    assert s("state") == 3
    assert s(":json on") == 0  # meta-commands still work
    s.close()


def test_the_bar_fits_the_terminal_dropping_the_least_important_fields_first():
    model = StatusModel(target="sim://default", connected=True, state=2, mode=0, cmdnum=3,
                        joints=(0.5, 0, 0.5, 0, 0.5, 0), tool_outputs=(1, 0), tool_inputs=(0, 1),
                        controller_do=1, controller_di=0, tcp_offset=(0, 0, 60, 0, 0, 0),
                        tcp_load=(0.3, 0, 0, 30))
    full = text(toolbar(model, json=True))
    assert "TCP 0.0 0.0 60.0 0.0 0.0 0.0" in full and "load 0.3 kg @0 0 30" in full
    widths = [len(full), len(full) - 1, 120, 100, 80, 60, 40]
    bars = [text(toolbar(model, json=True, width=w)) for w in widths]
    kept = text(toolbar(model, json=True, width=1))  # what always shows
    for w, bar in zip(widths, bars):
        assert len(bar) <= max(w, len(kept))
        assert "sim://default" in bar and "state 2" in bar and "F2 stop" in bar and "err 0" in bar
    assert bars[0] == full
    assert "load" not in bars[1] and "TCP 0.0" in bars[1]  # the payload goes first
    order = ["load", "TCP 0.0", "json", "queued", "gripper", "J (deg)", "mode 0"]
    gone = [next(i for i, bar in enumerate(bars) if name not in bar) for name in order]
    assert gone == sorted(gone)  # and then the others, least important first
    assert "J (deg) 28.6" in bars[2] and "J (deg)" not in bars[-1]
