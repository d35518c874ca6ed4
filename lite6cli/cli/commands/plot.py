"""`lite6 plot LOG -o PICTURE`: a `lite6 log` file drawn: values over time and the TCP path."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.output import emit
from ..options import json_option


@click.command(epilog="\b\nExamples:\n  lite6 log arm.csv --duration 1 && lite6 plot arm.csv -o arm.png\n"
               "  lite6 recipe plot recipes/pick_and_place.yaml --log arm.csv -o both.svg")
@click.argument("log_file", type=click.Path(dir_okay=False, exists=True), metavar="LOG")
@click.option("-o", "--output", required=True, type=click.Path(dir_okay=False), metavar="PICTURE",
              help="The picture to write: .svg, .png or .pdf.")
@json_option
@click.pass_obj
def command(env: Environment, log_file: str, output: str) -> None:
    """Draw LOG (CSV or JSON lines from `lite6 log`): joints against their limits, TCP
    position, speed and IO over time, and the TCP path in the views `recipe plot` uses.

    Needs matplotlib: pip install 'lite6cli[plot]'. Reads only the file.
    """
    from ...app.reportlog import read_log
    from ...plot.draw import draw, format_of, load_matplotlib
    from ...plot.logscene import scene

    format_of(output)
    load_matplotlib()
    picture = scene(read_log(log_file), log_file)
    draw(picture, output, views=bool(picture.segments))
    emit(env, {"log": log_file, "picture": output, "points": len(picture.points()),
               "series": [s.title for s in picture.series]},
         lambda e, d: e.stdout.write(f"{log_file}: drew {', '.join(d['series']) or 'nothing'} to {output}\n"))
