"""Every leaf command shows an example in its OWN --help, not only in its group's: a user who
asks `lite6 gpio tool delayed --help` sees how it is typed. tests/cli/test_examples.py runs them.

Exempt: the generated `lite6 proto NAME` commands (one per register of docs/PROTOCOL.md); their
group's help shows how they are typed. And hidden commands (`job exec`: what `run --detach`
starts; no one types it, and no help lists it).
"""

from __future__ import annotations

import click

from lite6cli.cli.main import cli


def _leaves(command: click.Command, ctx: click.Context, path: tuple[str, ...]):
    if not isinstance(command, click.Group):
        yield path, command
        return
    for name in command.list_commands(ctx):
        sub = command.get_command(ctx, name)
        if sub is not None:
            yield from _leaves(sub, click.Context(sub, parent=ctx, info_name=name), (*path, name))


def _has_example(command: click.Command) -> bool:
    return any(line.strip().startswith("lite6 ") for line in (command.epilog or "").splitlines())


def test_every_leaf_command_shows_an_example_in_its_own_help():
    leaves = list(_leaves(cli, click.Context(cli, info_name="lite6"), ()))
    assert len(leaves) > 100  # the walk reached the whole tree
    generated = [path for path, _ in leaves if path[0] == "proto" and len(path) == 2]
    assert generated  # the exemption below is for commands that exist
    missing = [" ".join(path) for path, command in leaves
               if path not in generated and not command.hidden and not _has_example(command)]
    assert not missing, "no `lite6 ...` example in the command's own --help epilog:\n  " + "\n  ".join(missing)


def test_an_example_in_the_group_alone_is_not_enough():
    group = click.Group("g", epilog="\b\nExample:\n  lite6 g leaf")
    group.add_command(click.Command("leaf", callback=lambda: None))
    assert _has_example(group) and not _has_example(group.commands["leaf"])
