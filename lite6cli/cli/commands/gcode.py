"""`lite6 gcode FILE|-`: a UFACTORY G-code program, validated completely, then run."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.output import emit
from ..options import json_option, number


@click.command(epilog="\b\nExamples:\n"
               "  lite6 gcode recipes/gcode/square.ngc --check   # validate from the arm's pose, move nothing\n"
               "  lite6 gcode recipes/gcode/square.ngc\n"
               "  printf 'G0 X200 Y0 Z200\\nG91 G1 Z20 F600\\n' | lite6 gcode -\n"
               "  lite6 -r tcp://127.0.0.1:2602 gcode recipes/gcode/circle.ngc --via-port")
@click.argument("file", type=click.File("r", encoding="utf-8", errors="replace"), metavar="FILE|-")
@click.option("--check", is_flag=True,
              help="Validate from the arm's current pose and rehearse the program on a throwaway simulator "
                   "started as the arm is (as `recipe check`); send nothing that moves it.")
@click.option("--via-port", is_flag=True,
              help="Send the lines to the controller's G-code port (504, shifted like the report ports) "
                   "instead of translating them here.")
@click.option("--wait-timeout", type=number(0, 86400, min_open=True), metavar="S",
              help="Give up waiting for the queue after S seconds (the arm is then stopped).")
@json_option
@click.pass_obj
def command(env: Environment, file, check: bool, via_port: bool, wait_timeout: float | None) -> None:
    """Run a UFACTORY G-code program (G0-G4, G17-G21, G90/G91(.1), M2/M30, M62-M68, M100-M104,
    M115, M116 P11/P12) by translating it to protocol commands.

    Every line is checked first: an unsupported word or a value out of range
    is reported with its line and column, and nothing is sent. Then the
    program runs from the arm's current pose; Ctrl-C or a signal stops the
    arm. X Y Z are mm (G20: inches), A B C the roll, pitch and yaw in
    degrees, F the speed in mm/min; G0 moves at 240 mm/s.
    """
    from ...gcode.front import run

    name = "<stdin>" if file.name == "<stdin>" else file.name
    data = run(env, name, file.read().splitlines(), check=check, via_port=via_port, wait_timeout=wait_timeout)
    emit(env, data, lambda e, d: e.stdout.write(
        f"{d['file']}: {d['lines']} lines, {d['moves']} moves " +
        (f"valid (nothing sent); {d['simulated']:.1f} s on the simulator\n" if d.get("checked")
         else f"done in {d['elapsed']:.1f} s\n")))
