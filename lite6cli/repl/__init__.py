"""`lite6 shell`: the interactive shell over the Click command tree (prompt-toolkit).

Nothing here is imported by `lite6 --help`: the `shell` command imports
`lite6cli.repl.app` only when it runs, and prompt-toolkit loads from there.
The modules that do not need prompt-toolkit (session, lines, meta, poses,
recorder, completion logic) stay importable without it.
"""
