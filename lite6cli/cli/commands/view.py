"""`lite6 view [RECIPE]`: the arm live in 3D in a browser, read-only (an optional extra, viser)."""

from __future__ import annotations

import click

from ...app.env import Environment
from ..options import view_options


@click.command(epilog="\b\nExamples:\n  lite6 view --port 8080\n"
               "  lite6 view recipes/pick_and_place.yaml --port 8081")
@click.argument("recipe", required=False, type=click.Path(dir_okay=False, exists=True), metavar="[RECIPE]")
@view_options
@click.pass_obj
def command(env: Environment, recipe: str | None, port: int, bind: str, open_browser: bool, fps: float,
            seconds: float | None) -> None:
    """Serve a page showing the arm live in 3D: the links as the keep-out check's capsules,
    the TCP frame, the scene's solids (--scene) and the status (state, mode, error, joints,
    pose), from the target's report streams. Several browsers may watch at once. With
    RECIPE, also its rehearsed path (as `recipe check` rehearses it, from the target's
    joints): the steps as labelled points, a failing step and contacts with the scene in
    red, and a ghost arm on a slider along the rehearsal; while `lite6 run RECIPE` runs it
    on the same target, the step it is on is highlighted. The view is read-only: it never
    moves the arm. Needs viser: pip install 'lite6cli[view]'.
    """
    from ...plot.viewserver import load_viser
    from ..liveview import address, serve

    address(bind)
    load_viser()  # before anything else: a missing extra is said at once, nothing opened
    if recipe is None:
        serve(env, port, bind, open_browser, fps, seconds)
        return
    from ...app.scene import merged
    from ...app.startpoint import from_target, say_not_copied
    from ...recipe.pathview import view as path_of
    from ...recipe.simcheck import check as simulate
    from ...recipe.validate import display_path, load_plan

    plan = load_plan(recipe)
    start = from_target(env, plan.robot)
    result = simulate(plan, trace=True, start=start, scene=merged(env.scene(), plan.scene))
    say_not_copied(env, start)
    path = path_of(plan, result, display_path(plan.path))
    if result.failure is not None or result.contacts:
        env.stderr.write(f"lite6: warning: {path.notes[0] if path.notes else result.failure} (drawn in red)\n")
    serve(env, port, bind, open_browser, fps, seconds, path, recipe, plan.digest)
