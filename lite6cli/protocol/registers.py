"""THE register table of the controller's private protocol.

Every register of docs/registers.yaml (140, grouped as there),
converted to Python so that importing it is cheap. Each entry gives the
number, snake_case name, group, a one-line description, the request
parameters (after the register byte) and response parameters (after the
state byte), other accepted layouts (older firmware, flags) and, for motion
registers, the modes that accept them.

This table is the single source of layouts: the codec, the simulator's
dispatch, `lite6 registers`, `lite6 raw` and frame tracing all read it.
Field types and byte order are explained in fields.py; tests/protocol/test_registers_yaml.py
keeps this table and docs/registers.yaml in step.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from .errors import CodecError, UnknownRegister
from .fields import Field as F
from .fields import Layout

TYPE_CHECKING = False  # annotations only: importing typing costs a one-off command ~3 ms
if TYPE_CHECKING:
    from typing import Any


def V(when: str, fields: Iterable[F]) -> Layout:
    """A variant layout and the condition under which it is used."""
    return Layout(fields, when)


class Register:
    """One register: number, name, group, layouts of its request and response.

    `modes`: the modes that accept this motion register (None: not a motion);
    `sdk_only`: absent from the manual, known from the vendor SDK. Compared by identity.
    """

    __slots__ = ("number", "name", "group", "description", "request", "response",
                 "request_variants", "response_variants", "modes", "sdk_only")

    def __init__(self, number: int, name: str, group: str, description: str, request: Layout,
                 response: Layout, request_variants: tuple[Layout, ...] = (),
                 response_variants: tuple[Layout, ...] = (), modes: tuple[int, ...] | None = None,
                 sdk_only: bool = False):
        self.number = number
        self.name = name
        self.group = group
        self.description = description
        self.request = request
        self.response = response
        self.request_variants = request_variants
        self.response_variants = response_variants
        self.modes = modes
        self.sdk_only = sdk_only

    def __repr__(self) -> str:
        return f"Register({self.number}, {self.name!r})"

    @property
    def hex(self) -> str:
        return f"0x{self.number:02X}"

    @property
    def is_motion(self) -> bool:
        return self.modes is not None

    @property
    def request_layouts(self) -> tuple[Layout, ...]:
        return (self.request, *self.request_variants)

    @property
    def response_layouts(self) -> tuple[Layout, ...]:
        return (self.response, *self.response_variants)

    def layouts(self, direction: str) -> tuple[Layout, ...]:
        """All layouts of 'request' or 'response', the main one first."""
        return self.request_layouts if direction == "request" else self.response_layouts

    def layout_for_size(self, direction: str, size: int) -> Layout:
        """The layout a payload of `size` bytes is in: fixed layouts win over variable ones."""
        layouts = self.layouts(direction)
        if len(layouts) == 1 and layouts[0].match(size) is not None:
            return layouts[0]
        for layout in sorted(layouts, key=lambda lay: not lay.fixed):
            if layout.match(size) is not None:
                return layout
        sizes = "; ".join(lay.describe_sizes() for lay in layouts)
        raise CodecError(
            f"register {self.number} ({self.name}): {size} {direction} parameter bytes "
            f"fit no layout (sizes {sizes})"
        )

    def layout_for_values(self, direction: str, values: Mapping[str, Any]) -> Layout:
        """The layout whose fields are exactly the given values (the main one if it fits)."""
        layouts = self.layouts(direction)
        if len(layouts) == 1:
            return layouts[0]
        for layout in layouts:
            if layout.accepts(values):
                return layout
        return layouts[0]  # encoding with it names what is missing or unknown

    def decode(self, direction: str, payload: bytes | memoryview, offset: int = 0) -> dict[str, Any]:
        size = len(payload) - offset
        layouts = self.request_layouts if direction == "request" else self.response_layouts
        for layout in layouts:  # the common case: the main layout matches
            plan = layout.match(size)
            if plan is not None and layout.fixed:
                return plan.unpack_from(payload, offset)
            break
        return self.layout_for_size(direction, size).decode(payload, offset)

    def reply_layout(self, request_index: int) -> Layout | None:
        """The response layout that answers request layout `request_index`, when the table pairs
        them (as many response as request layouts, e.g. get_joint_pos with `num`); else None."""
        if self.response_variants and len(self.response_variants) == len(self.request_variants):
            return self.response_layouts[request_index]
        return None

    def decode_reply(self, payload: bytes | memoryview, offset: int = 0,
                     layout: Layout | None = None) -> tuple[dict[str, Any], int]:
        """Response parameters and how many bytes they used: liberal in what the controller sends.

        One rule for every register (docs/PROTOCOL.md §15.16): a payload that is exactly one of
        the layouts decodes as that layout; a longer one decodes as the layout that uses the
        most of it, and the bytes after it are left over (the caller keeps them, `--trace` shows
        them); a payload shorter than every layout is a CodecError that says so. `layout`
        restricts the choice to the one the request asked for.
        """
        size = len(payload) - offset
        main = self.response if layout is None else layout
        plan = main.match(size)
        if plan is not None and main.fixed:  # the common case: exactly the main layout
            return plan.unpack_from(payload, offset), size
        layouts = self.response_layouts if layout is None else (layout,)
        for lay in sorted(layouts, key=lambda lay: not lay.fixed):
            plan = lay.match(size)
            if plan is not None:
                return plan.unpack_from(payload, offset), size
        best = None
        for lay in sorted(layouts, key=lambda lay: not lay.fixed):  # a tie: fixed, then main first
            plan = lay.match_prefix(size)
            if plan is not None and (best is None or plan.size > best.size):
                best = plan
        if best is None:
            sizes = "; ".join(lay.describe_sizes() for lay in layouts)
            raise CodecError(
                f"register {self.number} ({self.name}): a reply of {size} parameter bytes is "
                f"shorter than any form it has (sizes {sizes})"
            )
        return best.unpack_from(payload, offset), best.size

    def encode(
        self, direction: str, values: Mapping[str, Any] | None = None, variant: int | None = None
    ) -> bytes:
        """Encode parameters; `variant` picks a layout by index (0 = main), else the values do."""
        values = values or {}
        try:
            if variant is not None:
                layouts = self.layouts(direction)
                if not 0 <= variant < len(layouts):
                    raise CodecError(f"no layout variant {variant} (0..{len(layouts) - 1})")
                return layouts[variant].encode(values)
            return self.layout_for_values(direction, values).encode(values)
        except CodecError as exc:
            raise CodecError(f"register {self.number} ({self.name}) {direction}: {exc}") from None


def R(
    number: int,
    name: str,
    group: str,
    description: str,
    request: Iterable[F] = (),
    response: Iterable[F] = (),
    request_variants: tuple[Layout, ...] = (),
    response_variants: tuple[Layout, ...] = (),
    modes: tuple[int, ...] | None = None,
    sdk_only: bool = False,
) -> Register:
    return Register(
        number, name, group, description, Layout(request), Layout(response),
        request_variants, response_variants, modes, sdk_only,
    )


REGISTERS: tuple[Register, ...] = (
    # -- system ------------------------------------------------------
    R(1, 'get_version', 'system', 'Firmware version string (axis, device type, serial numbers, vX.Y.Z).',
      response=(
          F('version', 'str', 40, 'ascii_nul_padded'),
      ),
    ),
    R(2, 'get_robot_sn', 'system', 'Arm and control-box serial numbers.',
      response=(
          F('sn', 'str', 40, 'ascii_nul_separated'),
      ),
    ),
    R(3, 'check_verify', 'system', 'Verification check (SDK only).',
      response=(
          F('result', 'u8'),
      ),
      sdk_only=True,
    ),
    R(4, 'reload_dynamics', 'system', 'Reload the dynamics (friction) parameters.',
    ),
    R(5, 'get_report_tau_or_i', 'system', 'Whether reports carry joint torques (0) or currents (1).',
      response=(
          F('tau_or_i', 'u8'),
      ),
    ),
    R(6, 'get_tcp_rotation_radius', 'system', 'TCP rotation radius used for orientation speed scaling.',
      request=(
          F('value', 'u8'),
      ),
      response=(
          F('radius', 'fp32', 1, 'mm'),
      ),
    ),
    R(7, 'get_allow_approx_motion', 'system', 'Whether approximate motion near singularities is allowed.',
      response=(
          F('on', 'u8'),
      ),
      sdk_only=True,
    ),
    R(10, 'system_control', 'system', 'Shut down (1) or reboot (2) the controller system.',
      request=(
          F('value', 'u8'),
      ),
      response=(
          F('cmd_count', 'u16', optional=True),
      ),
    ),
    # -- control -----------------------------------------------------
    R(11, 'motion_en', 'control', 'Enable or disable the motors of one joint or all (servo 8).',
      request=(
          F('servo_id', 'u8'),
          F('enable', 'u8'),
      ),
    ),
    R(12, 'set_state', 'control', 'Set the motion state: 0 start, 3 pause, 4 stop, 6 decelerate-stop.',
      request=(
          F('state', 'u8'),
      ),
    ),
    R(13, 'get_state', 'control', 'Current motion state (1 moving, 2 standby, 3 paused, 4 stopped, 5 reset).',
      response=(
          F('state', 'u8'),
      ),
    ),
    R(14, 'get_cmdnum', 'control', 'Number of commands waiting in the controller buffer.',
      response=(
          F('cmdnum', 'u16'),
      ),
    ),
    R(15, 'get_error', 'control', 'Current controller error code and warning code.',
      response=(
          F('error_code', 'u8'),
          F('warn_code', 'u8'),
      ),
    ),
    R(16, 'clean_err', 'control', 'Clear the controller error (the arm must be re-enabled afterwards).',
    ),
    R(17, 'clean_war', 'control', 'Clear the controller warning.',
    ),
    R(18, 'set_brake', 'control', 'Release (1) or engage the brake of one joint or all (servo 8).',
      request=(
          F('servo_id', 'u8'),
          F('value', 'u8'),
      ),
    ),
    R(19, 'set_mode', 'control', 'Set the control mode (0 position, 1 servo, 2 teach, 4/5 velocity, 6/7 online).',
      request=(
          F('mode', 'u8'),
          F('detection', 'u8', optional=True, when='Python SDK: fw >= 1.10.0 (always sent, default 0); C++ SDK: only if > 0'),
      ),
    ),
    # -- motion ------------------------------------------------------
    R(21, 'move_line', 'motion', 'Linear move of the TCP to a pose (base or tool frame, RPY or axis-angle).',
      request=(
          F('pose', 'fp32', 6, 'mm,mm,mm,rad,rad,rad'),
          F('speed', 'fp32', 1, 'mm/s'),
          F('acc', 'fp32', 1, 'mm/s^2'),
          F('mvtime', 'fp32', 1, 's'),
          F('radius', 'fp32', 1, 'mm'),
          F('coord', 'u8'),
          F('is_axis_angle', 'u8'),
          F('only_check_type', 'u8'),
          F('motion_type', 'u8', optional=True, when='motion_type != 0'),
      ),
      response=(
          F('cmd_count', 'u16'),
          F('check_result', 'u8', optional=True, when='only_check_type > 0'),
      ),
      request_variants=(
        V('fw < 1.11.100, no radius, only_check_type == 0 (manual form)', (
            F('pose', 'fp32', 6, 'mm,mm,mm,rad,rad,rad'),
            F('speed', 'fp32', 1, 'mm/s'),
            F('acc', 'fp32', 1, 'mm/s^2'),
            F('mvtime', 'fp32', 1, 's'),
        )),
        V('fw < 1.11.100 with only_check_type > 0 or motion_type != 0', (
            F('pose', 'fp32', 6, 'mm,mm,mm,rad,rad,rad'),
            F('speed', 'fp32', 1, 'mm/s'),
            F('acc', 'fp32', 1, 'mm/s^2'),
            F('mvtime', 'fp32', 1, 's'),
            F('only_check_type', 'u8'),
            F('motion_type', 'u8', optional=True),
        )),
      ),
      modes=(0, 7),
    ),
    R(22, 'move_lineb', 'motion', 'Linear move with arc blending of the given radius.',
      request=(
          F('pose', 'fp32', 6, 'mm,mm,mm,rad,rad,rad'),
          F('speed', 'fp32', 1, 'mm/s'),
          F('acc', 'fp32', 1, 'mm/s^2'),
          F('mvtime', 'fp32', 1, 's'),
          F('radius', 'fp32', 1, 'mm'),
          F('only_check_type', 'u8', optional=True, when='only_check_type > 0 or motion_type != 0'),
          F('motion_type', 'u8', optional=True, when='motion_type != 0'),
      ),
      response=(
          F('cmd_count', 'u16'),
          F('check_result', 'u8', optional=True, when='only_check_type > 0'),
      ),
      modes=(0,),
    ),
    R(23, 'move_joint', 'motion', 'Joint-space move to a joint vector.',
      request=(
          F('joints', 'fp32', 7, 'rad'),
          F('speed', 'fp32', 1, 'rad/s'),
          F('acc', 'fp32', 1, 'rad/s^2'),
          F('mvtime', 'fp32', 1, 's'),
          F('only_check_type', 'u8', optional=True, when='only_check_type > 0'),
      ),
      response=(
          F('cmd_count', 'u16'),
          F('check_result', 'u8', optional=True, when='only_check_type > 0'),
      ),
      modes=(0, 6),
    ),
    R(24, 'move_jointb', 'motion', 'Joint-space move with blending of the given radius.',
      request=(
          F('joints', 'fp32', 7, 'rad'),
          F('speed', 'fp32', 1, 'rad/s'),
          F('acc', 'fp32', 1, 'rad/s^2'),
          F('radius', 'fp32', 1, 'mm'),
          F('only_check_type', 'u8', optional=True, when='only_check_type > 0'),
      ),
      response=(
          F('cmd_count', 'u16'),
          F('check_result', 'u8', optional=True, when='only_check_type > 0'),
      ),
      modes=(0,),
    ),
    R(25, 'move_home', 'motion', 'Move every joint to zero (home).',
      request=(
          F('speed', 'fp32', 1, 'rad/s'),
          F('acc', 'fp32', 1, 'rad/s^2'),
          F('mvtime', 'fp32', 1, 's'),
          F('only_check_type', 'u8', optional=True, when='only_check_type > 0'),
      ),
      response=(
          F('cmd_count', 'u16'),
          F('check_result', 'u8', optional=True, when='only_check_type > 0'),
      ),
      modes=(0,),
    ),
    R(26, 'sleep_instt', 'motion', 'Queued pause of the motion buffer for a number of seconds.',
      request=(
          F('seconds', 'fp32', 1, 's'),
      ),
      response=(
          F('cmd_count', 'u16'),
      ),
    ),
    R(27, 'move_circle', 'motion', 'Circular arc through pose 1 to pose 2, travelling a percentage of the circle.',
      request=(
          F('pose1', 'fp32', 6, 'mm,mm,mm,rad,rad,rad'),
          F('pose2', 'fp32', 6, 'mm,mm,mm,rad,rad,rad'),
          F('speed', 'fp32', 1, 'mm/s'),
          F('acc', 'fp32', 1, 'mm/s^2'),
          F('mvtime', 'fp32', 1, 's'),
          F('percent', 'fp32', 1, '% of full circle'),
          F('coord', 'u8'),
          F('is_axis_angle', 'u8'),
          F('only_check_type', 'u8'),
      ),
      response=(
          F('cmd_count', 'u16'),
          F('check_result', 'u8', optional=True, when='only_check_type > 0'),
      ),
      request_variants=(
        V('fw < 1.11.100 (manual form)', (
            F('pose1', 'fp32', 6, 'mm,mm,mm,rad,rad,rad'),
            F('pose2', 'fp32', 6, 'mm,mm,mm,rad,rad,rad'),
            F('speed', 'fp32', 1, 'mm/s'),
            F('acc', 'fp32', 1, 'mm/s^2'),
            F('mvtime', 'fp32', 1, 's'),
            F('percent', 'fp32', 1, '% of full circle'),
            F('only_check_type', 'u8', optional=True, when='only_check_type > 0'),
        )),
      ),
      modes=(0,),
    ),
    R(28, 'move_line_tool', 'motion', 'Linear move expressed in the tool frame.',
      request=(
          F('pose', 'fp32', 6, 'mm,mm,mm,rad,rad,rad'),
          F('speed', 'fp32', 1, 'mm/s'),
          F('acc', 'fp32', 1, 'mm/s^2'),
          F('mvtime', 'fp32', 1, 's'),
          F('only_check_type', 'u8', optional=True, when='only_check_type > 0 or motion_type != 0'),
          F('motion_type', 'u8', optional=True, when='motion_type != 0'),
      ),
      response=(
          F('cmd_count', 'u16'),
          F('check_result', 'u8', optional=True, when='only_check_type > 0'),
      ),
      modes=(0,),
    ),
    R(29, 'move_servoj', 'motion', 'Streamed joint target in servo mode (mode 1).',
      request=(
          F('joints', 'fp32', 7, 'rad'),
          F('speed', 'fp32'),
          F('acc', 'fp32'),
          F('mvtime', 'fp32', 1, 's'),
      ),
      modes=(1,),
    ),
    R(30, 'move_servo_cart', 'motion', 'Streamed Cartesian target in servo mode (mode 1).',
      request=(
          F('pose', 'fp32', 6, 'mm,mm,mm,rad,rad,rad'),
          F('speed', 'fp32'),
          F('acc', 'fp32'),
          F('coord', 'fp32'),
      ),
      modes=(1,),
    ),
    # -- motion_params -----------------------------------------------
    R(31, 'set_tcp_jerk', 'motion_params', 'Set the TCP (linear) jerk.',
      request=(
          F('jerk', 'fp32', 1, 'mm/s^3'),
      ),
      response=(
          F('cmd_count', 'u16'),
      ),
    ),
    R(32, 'set_tcp_maxacc', 'motion_params', 'Set the maximum TCP (linear) acceleration.',
      request=(
          F('acc', 'fp32', 1, 'mm/s^2'),
      ),
      response=(
          F('cmd_count', 'u16'),
      ),
    ),
    R(33, 'set_joint_jerk', 'motion_params', 'Set the joint jerk.',
      request=(
          F('jerk', 'fp32', 1, 'rad/s^3'),
      ),
      response=(
          F('cmd_count', 'u16'),
      ),
    ),
    R(34, 'set_joint_maxacc', 'motion_params', 'Set the maximum joint acceleration.',
      request=(
          F('acc', 'fp32', 1, 'rad/s^2'),
      ),
      response=(
          F('cmd_count', 'u16'),
      ),
    ),
    R(35, 'set_tcp_offset', 'motion_params', 'Set the TCP offset (tool frame relative to the flange).',
      request=(
          F('offset', 'fp32', 6, 'mm,mm,mm,rad,rad,rad'),
      ),
    ),
    R(36, 'set_load_param', 'motion_params', 'Set the TCP payload: mass and centre of mass.',
      request=(
          F('mass', 'fp32', 1, 'kg'),
          F('center_of_mass', 'fp32', 3, 'mm'),
      ),
    ),
    R(37, 'set_collis_sens', 'motion_params', 'Set the collision sensitivity (0 off, 1-5).',
      request=(
          F('sensitivity', 'u8'),
      ),
    ),
    R(38, 'set_teach_sens', 'motion_params', 'Set the teach (hand-guiding) sensitivity (1-5).',
      request=(
          F('sensitivity', 'u8'),
      ),
    ),
    R(39, 'clean_conf', 'motion_params', 'Restore the default configuration.',
    ),
    R(40, 'save_conf', 'motion_params', 'Save the current configuration persistently.',
    ),
    # -- state_query -------------------------------------------------
    R(41, 'get_tcp_pose', 'state_query', 'Current TCP pose (x, y, z, roll, pitch, yaw).',
      response=(
          F('pose', 'fp32', 6, 'mm,mm,mm,rad,rad,rad'),
      ),
    ),
    R(42, 'get_joint_pos', 'state_query', 'Current joint positions (optionally velocities and efforts).',
      response=(
          F('joints', 'fp32', 7, 'rad'),
      ),
      request_variants=(
        V('get_joint_states, fw >= 1.9.110', (
            F('num', 'u8'),
        )),
      ),
      response_variants=(
        V('request had num', (
            F('values', 'fp32', 'n'),
        )),
      ),
    ),
    R(43, 'get_ik', 'state_query', 'Inverse kinematics of a pose.',
      request=(
          F('pose', 'fp32', 6, 'mm,mm,mm,rad,rad,rad'),
          F('limited', 'u8', optional=True, when='fw >= 2.7.103 and (not limited or ref given)'),
          F('ref_joints', 'fp32', 7, 'rad', optional=True, when='ref angles given'),
      ),
      response=(
          F('joints', 'fp32', 7, 'rad'),
      ),
    ),
    R(44, 'get_fk', 'state_query', 'Forward kinematics of a joint vector.',
      request=(
          F('joints', 'fp32', 7, 'rad'),
      ),
      response=(
          F('pose', 'fp32', 6, 'mm,mm,mm,rad,rad,rad'),
      ),
    ),
    R(45, 'is_joint_limit', 'state_query', 'Whether a joint vector is outside the joint limits.',
      request=(
          F('joints', 'fp32', 7, 'rad'),
      ),
      response=(
          F('out_of_limit', 'u8'),
      ),
    ),
    R(46, 'is_tcp_limit', 'state_query', 'Whether a TCP pose is outside the Cartesian limits.',
      request=(
          F('pose', 'fp32', 6, 'mm,mm,mm,rad,rad,rad'),
      ),
      response=(
          F('out_of_limit', 'u8'),
      ),
    ),
    R(47, 'set_reduced_trsv', 'state_query', 'Set the reduced-mode maximum TCP speed.',
      request=(
          F('max_tcp_speed', 'fp32', 1, 'mm/s'),
      ),
      response=(
          F('cmd_count', 'u16', optional=True),
      ),
    ),
    R(48, 'set_reduced_p2pv', 'state_query', 'Set the reduced-mode maximum joint speed.',
      request=(
          F('max_joint_speed', 'fp32', 1, 'rad/s'),
      ),
      response=(
          F('cmd_count', 'u16', optional=True),
      ),
    ),
    R(49, 'get_reduced_mode', 'state_query', 'Whether reduced mode is on.',
      response=(
          F('on', 'u8'),
      ),
    ),
    R(50, 'set_reduced_mode', 'state_query', 'Turn reduced mode on or off.',
      request=(
          F('on', 'u8'),
      ),
    ),
    # -- settings ----------------------------------------------------
    R(51, 'set_gravity_dir', 'settings', 'Set the gravity direction in the base frame (mounting).',
      request=(
          F('direction', 'fp32', 3),
      ),
    ),
    R(52, 'set_limit_xyz', 'settings', 'Set the reduced-mode TCP boundary box.',
      request=(
          F('limits', 'i32', 6, 'mm', endian='le'),
      ),
    ),
    R(53, 'get_reduced_state', 'settings', 'Reduced-mode settings: boundary, speed caps, joint ranges, fence, rebound.',
      response=(
          F('reduced_on', 'u8'),
          F('tcp_boundary', 'i16', 6, 'mm'),
          F('max_tcp_speed', 'fp32', 1, 'mm/s'),
          F('max_joint_speed', 'fp32', 1, 'rad/s'),
          F('joint_ranges', 'fp32', 14, 'rad', optional=True, when='fw >= 1.2.11 (79-byte form)'),
          F('fence_on', 'u8', optional=True, when='79-byte form'),
          F('collision_rebound_on', 'u8', optional=True, when='79-byte form'),
      ),
    ),
    R(54, 'set_servot', 'settings', 'Joint torque command (no longer supported).',
      request=(
          F('joint_torques', 'fp32', 7),
      ),
    ),
    R(55, 'get_joint_tau', 'settings', 'Current joint torques.',
      response=(
          F('torques', 'fp32', 7, 'N*m'),
      ),
    ),
    R(58, 'set_reduced_jrange', 'settings', 'Set the reduced-mode joint ranges.',
      request=(
          F('ranges', 'fp32', 14, 'rad'),
      ),
    ),
    R(59, 'set_fence_on', 'settings', 'Turn the safety boundary (fence) on or off.',
      request=(
          F('on', 'u8'),
      ),
    ),
    R(60, 'set_collis_reb', 'settings', 'Turn collision rebound on or off.',
      request=(
          F('on', 'u8'),
      ),
    ),
    R(61, 'set_traj_record', 'settings', 'Start (1) or stop (0) trajectory recording.',
      request=(
          F('on', 'u8'),
      ),
    ),
    R(62, 'save_traj', 'settings', 'Save the recorded trajectory under a file name.',
      request=(
          F('filename', 'str', 81, 'ascii_nul_padded'),
      ),
      request_variants=(
        V('manual form: the bare name, unpadded', (
            F('filename', 'str', 'n', 'ascii'),
        )),
      ),
    ),
    R(63, 'load_traj', 'settings', 'Load a saved trajectory by file name.',
      request=(
          F('filename', 'str', 81, 'ascii_nul_padded'),
      ),
      request_variants=(
        V('manual form: the bare name, unpadded', (
            F('filename', 'str', 'n', 'ascii'),
        )),
      ),
    ),
    R(64, 'play_traj', 'settings', 'Play the loaded trajectory a number of times at a speed factor.',
      request=(
          F('times', 'i32', endian='le'),
          F('speed_factor', 'i32', endian='le'),
      ),
      request_variants=(
        V('legacy', (
            F('times', 'i32', endian='le'),
        )),
      ),
    ),
    R(65, 'get_traj_rw_status', 'settings', 'Trajectory load/save status.',
      response=(
          F('status', 'u8'),
      ),
    ),
    R(66, 'set_allow_approx_motion', 'settings', 'Allow (1) or forbid approximate motion near singularities.',
      request=(
          F('on', 'u8'),
      ),
    ),
    R(67, 'get_dh', 'settings', 'DH parameters (SDK only).',
      response=(
          F('dh_params', 'fp32', 28),
      ),
      sdk_only=True,
    ),
    R(68, 'set_dh', 'settings', 'Set the DH parameters (SDK only).',
      request=(
          F('dh_params', 'fp32', 28),
          F('flag', 'u8'),
      ),
      response=(
          F('result', 'u8'),
      ),
      sdk_only=True,
    ),
    R(69, 'get_movement', 'settings', 'The executing motion command\'s register, 0 when none (SDK only).',
      response=(
          F('movement', 'u8'),
      ),
      sdk_only=True,
    ),
    R(70, 'report_tau_or_i', 'settings', 'Select joint torques (0) or currents (1) in the reports.',
      request=(
          F('tau_or_i', 'u8'),
      ),
    ),
    R(71, 'set_timer', 'settings', 'Set a timed function call (SDK only).',
      request=(
          F('values', 'i32', 5, endian='le'),
      ),
      sdk_only=True,
    ),
    R(72, 'cancel_timer', 'settings', 'Cancel a timed function call (SDK only).',
      request=(
          F('timer_id', 'i32', endian='le'),
      ),
      sdk_only=True,
    ),
    R(73, 'set_world_offset', 'settings', 'Set the world (user base) frame offset.',
      request=(
          F('offset', 'fp32', 6, 'mm,mm,mm,rad,rad,rad'),
      ),
    ),
    R(74, 'cnter_reset', 'settings', 'Reset the counter shown in the rich report.',
      sdk_only=True,
    ),
    R(75, 'cnter_plus', 'settings', 'Increment the counter shown in the rich report.',
      sdk_only=True,
    ),
    R(76, 'cal_pose_offset', 'settings', 'Offset of pose 2 relative to pose 1.',
      request=(
          F('pose1', 'fp32', 6, 'mm,mm,mm,rad,rad,rad'),
          F('pose2', 'fp32', 6, 'mm,mm,mm,rad,rad,rad'),
          F('orient_type_in', 'u8'),
          F('orient_type_out', 'u8'),
      ),
      response=(
          F('offset', 'fp32', 6, 'mm,mm,mm,rad,rad,rad'),
      ),
    ),
    R(77, 'set_self_collis_check', 'settings', 'Turn self-collision checking on or off.',
      request=(
          F('on', 'u8'),
      ),
    ),
    R(78, 'set_collis_tool', 'settings', 'Declare the end-effector model for self-collision checking.',
      request=(
          F('params', 'fp32', 'n', 'mm'),
          F('tool_type', 'u8'),
      ),
      request_variants=(
        V('built-in model (no params)', (
            F('tool_type', 'u8'),
        )),
      ),
    ),
    R(79, 'set_simulation_robot', 'settings', 'Simulation robot: plan without moving the arm.',
      request=(
          F('on', 'u8'),
      ),
    ),
    R(80, 'set_cartv_continue', 'settings', 'Make Cartesian velocity commands continuous.',
      request=(
          F('on', 'u8'),
      ),
    ),
    R(81, 'vc_set_jointv', 'settings', 'Joint velocity command (mode 4), optionally for a duration.',
      request=(
          F('joint_speeds', 'fp32', 7, 'rad/s'),
          F('sync', 'u8'),
          F('duration', 'fp32', 1, 's', optional=True, when='fw >= 1.8.0 and duration >= 0'),
      ),
      modes=(4,),
    ),
    R(82, 'vc_set_cartv', 'settings', 'Cartesian velocity command (mode 5), optionally for a duration.',
      request=(
          F('speeds', 'fp32', 6, 'mm/s,mm/s,mm/s,rad/s,rad/s,rad/s'),
          F('coord', 'u8'),
          F('duration', 'fp32', 1, 's', optional=True, when='fw >= 1.8.0 and duration >= 0'),
      ),
      modes=(5,),
    ),
    R(83, 'move_relative', 'settings', 'Relative move, Cartesian or joint.',
      request=(
          F('delta', 'fp32', 7),
          F('speed', 'fp32'),
          F('acc', 'fp32'),
          F('mvtime', 'fp32', 1, 's'),
          F('radius', 'fp32', 1, 'mm'),
          F('is_joint_motion', 'u8'),
          F('is_axis_angle', 'u8'),
          F('only_check_type', 'u8', optional=True, when='only_check_type > 0 or motion_type != 0'),
          F('motion_type', 'u8', optional=True, when='motion_type != 0'),
      ),
      response=(
          F('cmd_count', 'u16', optional=True),
          F('check_result', 'u8', optional=True, when='only_check_type > 0'),
      ),
      modes=(0,),
    ),
    R(91, 'get_tcp_pose_aa', 'settings', 'Current TCP pose with axis-angle orientation.',
      response=(
          F('pose_aa', 'fp32', 6, 'mm,mm,mm,rad,rad,rad'),
      ),
    ),
    R(92, 'move_line_aa', 'settings', 'Linear move to an axis-angle pose, absolute or relative.',
      request=(
          F('pose_aa', 'fp32', 6, 'mm,mm,mm,rad,rad,rad'),
          F('speed', 'fp32', 1, 'mm/s'),
          F('acc', 'fp32', 1, 'mm/s^2'),
          F('mvtime', 'fp32', 1, 's'),
          F('coord', 'u8'),
          F('relative', 'u8'),
          F('only_check_type', 'u8', optional=True, when='only_check_type > 0 or motion_type != 0'),
          F('motion_type', 'u8', optional=True, when='motion_type != 0'),
      ),
      response=(
          F('cmd_count', 'u16'),
          F('check_result', 'u8', optional=True, when='only_check_type > 0'),
      ),
      modes=(0,),
    ),
    R(93, 'move_servo_cart_aa', 'settings', 'Streamed axis-angle Cartesian target in servo mode (mode 1).',
      request=(
          F('pose_aa', 'fp32', 6, 'mm,mm,mm,rad,rad,rad'),
          F('speed', 'fp32'),
          F('acc', 'fp32'),
          F('tool_coord', 'i32', endian='le'),
          F('relative', 'u8'),
      ),
      modes=(1,),
    ),
    # -- servo -------------------------------------------------------
    R(101, 'servo_w16b', 'servo', 'Write a 16-bit servo register.',
      request=(
          F('axis', 'u8'),
          F('addr', 'u16'),
          F('value', 'fp32'),
      ),
      sdk_only=True,
    ),
    R(102, 'servo_r16b', 'servo', 'Read a 16-bit servo register.',
      request=(
          F('axis', 'u8'),
          F('addr', 'u16'),
      ),
      response=(
          F('value', 'i32', endian='be'),
      ),
      sdk_only=True,
    ),
    R(103, 'servo_w32b', 'servo', 'Write a 32-bit servo register.',
      request=(
          F('axis', 'u8'),
          F('addr', 'u16'),
          F('value', 'fp32'),
      ),
      sdk_only=True,
    ),
    R(104, 'servo_r32b', 'servo', 'Read a 32-bit servo register.',
      request=(
          F('axis', 'u8'),
          F('addr', 'u16'),
      ),
      response=(
          F('value', 'i32', endian='be'),
      ),
      sdk_only=True,
    ),
    R(105, 'servo_zero', 'servo', 'Set the current position of a joint as its zero.',
      request=(
          F('axis', 'u8'),
      ),
      sdk_only=True,
    ),
    R(106, 'servo_dbmsg', 'servo', 'Status and error code of each servo and the end board.',
      response=(
          F('status_code_pairs', 'u8', 16),
      ),
    ),
    R(107, 'servo_error', 'servo', 'Read a servo error register.',
      request=(
          F('axis', 'u8'),
          F('addr', 'u16'),
      ),
      response=(
          F('value', 'i32', endian='be'),
      ),
      sdk_only=True,
    ),
    R(111, 'cali_tcp_pose', 'servo', 'Calibrate the TCP position offset from four poses.',
      request=(
          F('four_poses', 'fp32', 24),
      ),
      response=(
          F('tcp_xyz', 'fp32', 3, 'mm'),
      ),
      sdk_only=True,
    ),
    R(112, 'cali_tcp_orient', 'servo', 'Calibrate the TCP orientation offset.',
      request=(
          F('rpy_be_rpy_bt', 'fp32', 6),
      ),
      response=(
          F('rpy', 'fp32', 3, 'rad'),
      ),
      sdk_only=True,
    ),
    R(113, 'cali_wrld_orient', 'servo', 'Calibrate the world frame orientation from three poses.',
      request=(
          F('three_poses', 'fp32', 18),
          F('mode', 'u8'),
          F('trust_ind', 'u8'),
      ),
      response=(
          F('rpy', 'fp32', 3, 'rad'),
      ),
      sdk_only=True,
    ),
    R(114, 'cali_wrld_pose', 'servo', 'Calibrate the world frame position.',
      request=(
          F('rpy_ub_pos_b_uorg', 'fp32', 6),
      ),
      response=(
          F('xyz', 'fp32', 3, 'mm'),
      ),
      sdk_only=True,
    ),
    R(115, 'iden_fric', 'servo', 'Identify the joint friction parameters.',
      request=(
          F('robot_sn', 'str', 14, 'ascii'),
      ),
      response=(
          F('result', 'fp32'),
      ),
    ),
    # -- tool_io -----------------------------------------------------
    R(123, 'tgpio_mb_tiout', 'tool_io', 'Set the tool Modbus-RTU timeout.',
      request=(
          F('timeout', 'u16', 1, 'ms'),
      ),
      sdk_only=True,
    ),
    R(124, 'rs485_rtu', 'tool_io', 'Tool RS-485 Modbus-RTU passthrough.',
      request=(
          F('host_id', 'u8'),
          F('rtu_frame', 'bytes', 'n'),
      ),
      response=(
          F('host_id', 'u8'),
          F('rtu_reply', 'bytes', 'n'),
      ),
      sdk_only=True,
    ),
    R(125, 'tgpio_err', 'tool_io', 'End-board / tool error information.',
      response=(
          F('err', 'u8', 2),
      ),
      sdk_only=True,
    ),
    R(127, 'tgpio_w16b', 'tool_io', 'Write a 16-bit tool (end-board) register: tool digital outputs.',
      request=(
          F('host_id', 'u8'),
          F('addr', 'u16'),
          F('value', 'fp32'),
          F('sync', 'u8', optional=True, when='fw >= 2.4.101'),
      ),
    ),
    R(128, 'tgpio_r16b', 'tool_io', 'Read a 16-bit tool register: tool digital and analog inputs.',
      request=(
          F('host_id', 'u8'),
          F('addr', 'u16'),
      ),
      response=(
          F('value', 'i32', endian='be'),
      ),
    ),
    R(129, 'tgpio_w32b', 'tool_io', 'Write a 32-bit tool register.',
      request=(
          F('host_id', 'u8'),
          F('addr', 'u16'),
          F('value', 'fp32'),
      ),
      sdk_only=True,
    ),
    R(130, 'tgpio_r32b', 'tool_io', 'Read a 32-bit tool register.',
      request=(
          F('host_id', 'u8'),
          F('addr', 'u16'),
      ),
      response=(
          F('value', 'i32', endian='be'),
      ),
      sdk_only=True,
    ),
    # -- controller_gpio ---------------------------------------------
    R(131, 'cgpio_get_digit', 'controller_gpio', 'Controller digital inputs (bit per input).',
      response=(
          F('inputs', 'u16'),
      ),
    ),
    R(132, 'cgpio_get_analog1', 'controller_gpio', 'Controller analog input 1 (raw 0-4095 = 0-10 V).',
      response=(
          F('raw', 'u16', 1, '0-4095 = 0-10 V'),
      ),
    ),
    R(133, 'cgpio_get_analog2', 'controller_gpio', 'Controller analog input 2 (raw 0-4095 = 0-10 V).',
      response=(
          F('raw', 'u16', 1, '0-4095 = 0-10 V'),
      ),
    ),
    R(134, 'cgpio_set_digit', 'controller_gpio', 'Set a controller digital output.',
      request=(
          F('word_0_7', 'u16'),
          F('word_8_15', 'u16', optional=True, when='io >= 8'),
          F('sync', 'u8', optional=True, when='fw >= 2.4.101'),
      ),
    ),
    R(135, 'cgpio_set_analog1', 'controller_gpio', 'Set controller analog output 1.',
      request=(
          F('raw', 'u16'),
          F('sync', 'u8', optional=True, when='fw >= 2.4.101'),
      ),
    ),
    R(136, 'cgpio_set_analog2', 'controller_gpio', 'Set controller analog output 2.',
      request=(
          F('raw', 'u16'),
          F('sync', 'u8', optional=True, when='fw >= 2.4.101'),
      ),
    ),
    R(137, 'cgpio_set_in_fun', 'controller_gpio', 'Configure the function of a controller input.',
      request=(
          F('io', 'u8'),
          F('function', 'u8'),
      ),
    ),
    R(138, 'cgpio_set_out_fun', 'controller_gpio', 'Configure the function of a controller output.',
      request=(
          F('io', 'u8'),
          F('function', 'u8'),
      ),
    ),
    R(139, 'cgpio_get_state', 'controller_gpio', 'Complete controller GPIO state: levels, analog values, function configs.',
      response=(
          F('module_state', 'u8'),
          F('module_error', 'u8'),
          F('di_func_state', 'u16'),
          F('di_config_state', 'u16'),
          F('do_func_state', 'u16'),
          F('do_config_state', 'u16'),
          F('analog_in', 'u16', 2),
          F('analog_out', 'u16', 2),
          F('input_func_config_ci', 'u8', 8),
          F('output_func_config_co', 'u8', 8),
          F('input_config_di', 'u8', 8, optional=True, when='1300-series box (length >= 50)'),
          F('output_config_do', 'u8', 8, optional=True, when='1300-series box'),
      ),
    ),
    R(140, 'get_pwr_version', 'controller_gpio', 'Power-board version.',
      response=(
          F('version', 'u8', 6),
      ),
      sdk_only=True,
    ),
    R(141, 'get_hd_types', 'controller_gpio', 'Hardware types.',
      response=(
          F('types', 'u8', 2),
      ),
      sdk_only=True,
    ),
    # -- position_io -------------------------------------------------
    R(142, 'delayed_cgpio_set', 'position_io', 'Set a controller digital output after a delay.',
      request=(
          F('io', 'u8'),
          F('level', 'u8'),
          F('delay', 'fp32', 1, 's'),
      ),
    ),
    R(143, 'delayed_tgpio_set', 'position_io', 'Set a tool digital output after a delay.',
      request=(
          F('io', 'u8'),
          F('level', 'u8'),
          F('delay', 'fp32', 1, 's'),
      ),
    ),
    R(144, 'position_cgpio_set', 'position_io', 'Set a controller digital output when the TCP passes a point.',
      request=(
          F('io', 'u8'),
          F('level', 'u8'),
          F('xyz', 'fp32', 3, 'mm'),
          F('tolerance_radius', 'fp32', 1, 'mm'),
      ),
    ),
    R(145, 'position_tgpio_set', 'position_io', 'Set a tool digital output when the TCP passes a point.',
      request=(
          F('io', 'u8'),
          F('level', 'u8'),
          F('xyz', 'fp32', 3, 'mm'),
          F('tolerance_radius', 'fp32', 1, 'mm'),
      ),
    ),
    R(146, 'set_io_stop_reset', 'position_io', 'Reset outputs when the arm enters the stopped state.',
      request=(
          F('io_type', 'u8'),
          F('on', 'u8'),
      ),
      response=(
          F('cmd_count', 'u16', optional=True),
      ),
    ),
    R(147, 'position_cgpio_set_analog', 'position_io', 'Set a controller analog output when the TCP passes a point.',
      request=(
          F('io', 'u8'),
          F('raw', 'u16', 1, '0-4095 = 0-10 V'),
          F('xyz', 'fp32', 3, 'mm'),
          F('tolerance_radius', 'fp32', 1, 'mm'),
      ),
    ),
    # -- ft_sensor ---------------------------------------------------
    R(150, 'ftsensor_get_data_old', 'ft_sensor', 'Force-torque sensor data (old firmware).',
      response=(
          F('data', 'fp32', 6),
      ),
      sdk_only=True,
    ),
    R(200, 'ftsensor_get_data', 'ft_sensor', 'Force-torque sensor data.',
      response=(
          F('data', 'fp32', 6),
      ),
      request_variants=(
        V('raw data', (
            F('raw', 'u8'),
        )),
      ),
      sdk_only=True,
    ),
    R(201, 'ftsensor_enable', 'ft_sensor', 'Enable the force-torque sensor.',
      request=(
          F('on', 'u8'),
      ),
      sdk_only=True,
    ),
    R(202, 'ftsensor_set_mode', 'ft_sensor', 'Set the force-torque sensor application mode.',
      request=(
          F('app_code', 'u8'),
      ),
      sdk_only=True,
    ),
    R(203, 'ftsensor_get_mode', 'ft_sensor', 'Force-torque sensor application mode.',
      response=(
          F('app_code', 'u8'),
      ),
      sdk_only=True,
    ),
    # -- identification ----------------------------------------------
    R(204, 'iden_load', 'identification', 'Identify the payload (takes minutes).',
      request=(
          F('type', 'u8'),
          F('estimated_mass', 'fp32', 1, 'kg', optional=True, when='estimated mass > 0 (SDK: 0.5 for type 1, fw >= 1.9.100)'),
      ),
      response=(
          F('result', 'fp32', 4),
      ),
      response_variants=(
        V('type 0', (
            F('result', 'fp32', 10),
        )),
      ),
    ),
    # -- ft_sensor ---------------------------------------------------
    R(205, 'ftsensor_set_load_offset', 'ft_sensor', 'Set the force-torque sensor load offset.',
      request=(
          F('iden_result', 'fp32', 10),
      ),
      sdk_only=True,
    ),
    R(206, 'ftsensor_set_zero', 'ft_sensor', 'Zero the force-torque sensor.',
      sdk_only=True,
    ),
    R(207, 'admittance_config', 'ft_sensor', 'Admittance control configuration.',
      request=(
          F('coord', 'u8'),
          F('c_axis', 'u8', 6),
          F('m', 'fp32', 6),
          F('k', 'fp32', 6),
          F('b', 'fp32', 6),
      ),
      sdk_only=True,
    ),
    R(208, 'force_ctrl_pid', 'ft_sensor', 'Force control PID gains.',
      request=(
          F('kp', 'fp32', 6),
          F('ki', 'fp32', 6),
          F('kd', 'fp32', 6),
          F('xe_limit', 'fp32', 6),
      ),
      sdk_only=True,
    ),
    R(209, 'force_ctrl_config', 'ft_sensor', 'Force control configuration.',
      request=(
          F('coord', 'u8'),
          F('c_axis', 'u8', 6),
          F('f_ref', 'fp32', 6),
          F('limits', 'fp32', 6),
      ),
      sdk_only=True,
    ),
    R(210, 'admittance_ctrl_mkb', 'ft_sensor', 'Admittance control mass, stiffness and damping.',
      request=(
          F('m', 'fp32', 6),
          F('k', 'fp32', 6),
          F('b', 'fp32', 6),
      ),
      sdk_only=True,
    ),
    R(211, 'admittance_ctrl_config', 'ft_sensor', 'Admittance control axes.',
      request=(
          F('coord', 'u8'),
          F('c_axis', 'u8', 6),
      ),
      sdk_only=True,
    ),
    R(212, 'ftsensor_get_config', 'ft_sensor', 'Force-torque sensor configuration.',
      response=(
          F('config', 'bytes', 280),
      ),
      sdk_only=True,
    ),
    # -- misc --------------------------------------------------------
    R(230, 'get_traj_speeding', 'misc', 'Trajectory overspeed check.',
      request=(
          F('rate', 'u8'),
      ),
      response=(
          F('value1', 'i32', endian='be'),
          F('value2', 'i32', endian='be'),
          F('speed', 'fp32', 1, 'rad/s'),
      ),
      sdk_only=True,
    ),
    R(231, 'get_max_joint_velocity', 'misc', 'Maximum joint velocity for a TCP speed.',
      request=(
          F('tcp_speed', 'fp32'),
          F('joints', 'fp32', 7, 'rad'),
      ),
      response=(
          F('max_joint_velocity', 'fp32'),
      ),
      sdk_only=True,
    ),
    R(232, 'set_common_param', 'misc', 'Set a common parameter.',
      request=(
          F('param_type', 'u8'),
          F('value', 'bytes', 'n'),
      ),
      sdk_only=True,
    ),
    R(233, 'get_common_param', 'misc', 'Read a common parameter.',
      request=(
          F('param_type', 'u8'),
      ),
      response=(
          F('value', 'bytes', 'n'),
      ),
      sdk_only=True,
    ),
    R(234, 'get_common_info', 'misc', 'Read common information.',
      request=(
          F('info_type', 'u8'),
      ),
      response=(
          F('value', 'bytes', 'n'),
      ),
      sdk_only=True,
    ),
    # -- rs485 -------------------------------------------------------
    R(240, 'tgpio_com_tiout', 'rs485', 'Set the RS-485 transparent transmission timeout.',
      request=(
          F('timeout', 'u16', 1, 'ms'),
      ),
    ),
    R(241, 'rs485_agent', 'rs485', 'Raw RS-485 transparent transmission.',
      request=(
          F('host_id', 'u8'),
          F('data', 'bytes', 'n'),
      ),
      response=(
          F('host_id', 'u8'),
          F('data', 'bytes', 'n'),
      ),
    ),
    # -- feedback ----------------------------------------------------
    R(253, 'feedback_check', 'feedback', 'Ask for feedback once all queued tasks are done.',
      sdk_only=True,
    ),
    R(254, 'set_feedback_type', 'feedback', 'Select which motion feedback frames this connection receives.',
      request=(
          F('mask', 'u8'),
      ),
      sdk_only=True,
    ),
)

GROUPS: tuple[str, ...] = tuple(dict.fromkeys(r.group for r in REGISTERS))
BY_NUMBER: dict[int, Register] = {r.number: r for r in REGISTERS}
BY_NAME: dict[str, Register] = {r.name: r for r in REGISTERS}


def lookup(key: int | str) -> Register:
    """A register by number (23, "23", "0x17") or name ("move_joint", "MOVE-JOINT")."""
    if isinstance(key, int):
        number = key
    else:
        text = key.strip()
        try:
            number = int(text, 0)
        except ValueError:
            name = text.lower().replace("-", "_")
            if name in BY_NAME:
                return BY_NAME[name]
            raise UnknownRegister(f"no register named {key!r}") from None
    try:
        return BY_NUMBER[number]
    except KeyError:
        raise UnknownRegister(f"no register {number}") from None
