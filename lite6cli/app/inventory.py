"""The inventory of arms: Ansible's YAML inventory format, so one file serves lite6 and Ansible.

`-i FILE`, else LITE6_INVENTORY, else `$XDG_CONFIG_HOME/lite6/inventory.yaml` if it exists
(docs/AUTOMATION.md §1). Groups hold `hosts`, `children` and `vars`; a host's vars are its
groups' vars (outer groups first) under its own. A host's target is `lite6_target`, else
`ansible_host` (TCP, port `lite6_port` or 502), else its name: `lite6_target` wins because
several simulators share 127.0.0.1. `lite6_serial`, when given, is checked on connect.

Read only when `-r` names something that is not a target spelled out (`sim`, `sim://NAME`,
`tcp://...`), so the quick path never loads yaml for those.
"""

from __future__ import annotations

import os
from collections.abc import Mapping

from ..errors import BadInput
from ..records import Record

TYPE_CHECKING = False
if TYPE_CHECKING:
    from typing import Any

SECTION_KEYS = ("hosts", "children", "vars")


class Host(Record):
    """One arm of the inventory: its name, target, expected serial (or None) and merged vars."""

    __slots__ = ("name", "target", "serial", "vars", "groups")

    def __init__(self, name: str, target: str, serial: str | None, vars: dict[str, Any], groups: list[str]):
        self.name = name
        self.target = target
        self.serial = serial
        self.vars = vars
        self.groups = groups


class Inventory(Record):
    __slots__ = ("path", "hosts", "groups")

    def __init__(self, path: str, hosts: dict[str, Host], groups: dict[str, list[str]]):
        self.path = path
        self.hosts = hosts  # name -> Host, in file order
        self.groups = groups  # group -> host names, in file order ("all" included)

    def select(self, pattern: str) -> list[Host]:
        """`@GROUP` (or `@all`): its hosts; `NAME`: that host. Unknown: exit 2 naming what exists."""
        if pattern.startswith("@"):
            group = pattern[1:]
            if group not in self.groups:
                raise BadInput(f"-r {pattern}: no group {group!r} in {self.path}",
                               hint=f"groups: {', '.join(sorted(self.groups))}")
            return [self.hosts[h] for h in self.groups[group]]
        if pattern not in self.hosts:
            raise BadInput(f"-r {pattern}: no host {pattern!r} in {self.path}",
                           hint=f"hosts: {', '.join(self.hosts) or '(none)'}")
        return [self.hosts[pattern]]


def inventory_path(option: str | None, environ: Mapping[str, str]) -> str | None:
    """-i FILE, else LITE6_INVENTORY, else the config folder's inventory.yaml if there is one."""
    for value in (option, environ.get("LITE6_INVENTORY")):
        if value:
            return value
    from ..paths import config_path

    path = os.path.join(os.path.dirname(config_path(environ)), "inventory.yaml")
    return path if os.path.exists(path) else None


def spelled_target(text: str) -> bool:
    """A target written out (never an inventory name): sim, sim://NAME, tcp://..., HOST:PORT."""
    return text in ("", "sim") or "://" in text or ":" in text


_loaded: dict[str, tuple[tuple[int, int], Inventory]] = {}  # path -> (mtime, size), its inventory


def load(path: str) -> Inventory:
    """The inventory at `path`, read once per process while the file is unchanged: a fan-out's
    every arm looks its name up in it, and parsing YAML is most of what one arm's read costs."""
    try:
        st = os.stat(path)
        stamp = (st.st_mtime_ns, st.st_size)
    except OSError:
        return _load(path)  # says why
    kept = _loaded.get(path)
    if kept is not None and kept[0] == stamp:
        return kept[1]
    inventory = _load(path)
    _loaded[path] = (stamp, inventory)
    return inventory


def _load(path: str) -> Inventory:
    import yaml

    try:
        with open(path, encoding="utf-8") as f:
            # libyaml's loader where it is built (10x faster); the inventory needs no line marks
            data = yaml.load(f.read(), Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    except FileNotFoundError:
        raise BadInput(f"inventory {path}: no such file") from None
    except (OSError, yaml.YAMLError) as exc:
        raise BadInput(f"inventory {path}: {exc}") from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise BadInput(f"inventory {path}: expected a mapping of groups (Ansible's YAML inventory)")
    hosts: dict[str, dict[str, Any]] = {}  # name -> own vars
    host_groups: dict[str, list[tuple[int, str]]] = {}
    group_vars: dict[str, dict[str, Any]] = {}
    members: dict[str, list[str]] = {}

    def walk(name: str, body: Any, depth: int, trail: tuple[str, ...]) -> list[str]:
        if name in trail:
            raise BadInput(f"inventory {path}: group {name!r} contains itself")
        if body is None:
            body = {}
        if not isinstance(body, dict) or set(body) - set(SECTION_KEYS):
            extra = sorted(set(body) - set(SECTION_KEYS)) if isinstance(body, dict) else []
            raise BadInput(f"inventory {path}: group {name!r} must be a mapping of hosts, children and vars"
                           + (f" (not {', '.join(map(str, extra))})" if extra else ""))
        found = members.setdefault(name, [])
        for section in SECTION_KEYS:
            if body.get(section) is not None and not isinstance(body[section], dict):
                raise BadInput(f"inventory {path}: {name}.{section} must be a mapping")
        group_vars.setdefault(name, {}).update(body.get("vars") or {})
        for host, own in (body.get("hosts") or {}).items():
            host = str(host)
            if own is not None and not isinstance(own, dict):
                raise BadInput(f"inventory {path}: host {host!r} in {name!r}: its vars must be a mapping")
            hosts.setdefault(host, {}).update(own or {})
            host_groups.setdefault(host, []).append((depth, name))
            if host not in found:
                found.append(host)
        for child, child_body in (body.get("children") or {}).items():
            for host in walk(str(child), child_body, depth + 1, trail + (name,)):
                if host not in found:
                    found.append(host)
        return found

    for top, body in data.items():
        walk(str(top), body, 0 if top == "all" else 1, ())
    members["all"] = list(hosts)
    out = {}
    for name, own in hosts.items():
        merged: dict[str, Any] = dict(group_vars.get("all", {}))
        groups = sorted(set(host_groups.get(name, [])))
        for _depth, group in groups:
            merged.update(group_vars.get(group, {}))
        merged.update(own)
        if isinstance(merged.get("lite6_scene"), str):  # a file beside the inventory, as Ansible's are
            merged["lite6_scene"] = os.path.join(os.path.dirname(os.path.abspath(path)),
                                                 os.path.expanduser(merged["lite6_scene"]))
        elif merged.get("lite6_scene") is not None:
            raise BadInput(f"inventory {path}: host {name!r}: lite6_scene must be a scene file's path")
        out[name] = Host(name, _target_of(path, name, merged), _serial_of(path, name, merged), merged,
                         [g for _d, g in groups])
    return Inventory(path, out, members)


def _target_of(path: str, name: str, hostvars: Mapping[str, Any]) -> str:
    from ..client.targets import parse_target

    if hostvars.get("lite6_target"):
        text = str(hostvars["lite6_target"])
    else:
        address = str(hostvars.get("ansible_host") or name)
        port = hostvars.get("lite6_port")
        text = f"tcp://{address}" + (f":{port}" if port is not None else "")
    try:
        return str(parse_target(text))
    except BadInput as exc:
        raise BadInput(f"inventory {path}: host {name!r}: {exc}") from None


def _serial_of(path: str, name: str, hostvars: Mapping[str, Any]) -> str | None:
    serial = hostvars.get("lite6_serial")
    if serial is None:
        return None
    if not isinstance(serial, str) or not serial.strip():
        raise BadInput(f"inventory {path}: host {name!r}: lite6_serial must be a serial number (text)")
    return serial.strip()


def lookup(robot: str | None, inventory: str | None, environ: Mapping[str, str],
           config: Mapping[str, Any]) -> Host | None:
    """The inventory host that -r (else LITE6_ROBOT, else the config's robot) names, or None when
    it names a target directly. A bare word with an inventory in force must be one of its hosts."""
    text = next((str(v) for v in (robot, environ.get("LITE6_ROBOT"), config.get("robot")) if v), "")
    if spelled_target(text):
        return None
    path = inventory_path(inventory, environ)
    if path is None:
        if text.startswith("@"):
            raise BadInput(f"-r {text}: a group needs an inventory (-i FILE, LITE6_INVENTORY, or "
                           "$XDG_CONFIG_HOME/lite6/inventory.yaml)")
        return None
    inv = load(path)
    if text in inv.hosts:
        return inv.hosts[text]
    if text.startswith("@"):
        hosts = inv.select(text)
        if len(hosts) == 1:
            return hosts[0]
        raise BadInput(f"-r {text}: a group of {len(hosts)} arms needs the fan-out (lite6 -r {text} COMMAND)")
    return None  # a host name or address of its own (tcp): not an inventory name


def arm_key(robot: str | None, inventory: str | None, environ: Mapping[str, str],
            config: Mapping[str, Any]) -> str | None:
    """What tells this arm apart in the files lite6 keeps per arm (a recipe's checkpoint): the
    inventory's `lite6_serial`, else the host's name, else the target (`tcp://HOST:PORT`,
    `sim://NAME`); None for the default simulator, whose files keep their plain names. Read
    without connecting (docs/AUTOMATION.md §2)."""
    from ..client.targets import resolve_target

    host = lookup(robot, inventory, environ, config)
    if host is not None:
        return host.serial or host.name
    target = str(resolve_target(robot, environ, config))
    return None if target == "sim://default" else target
