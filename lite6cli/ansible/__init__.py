"""The Ansible collection `lite6.arm` (docs/AUTOMATION.md §5), shipped inside the package.

`ansible_collections/lite6/arm/` holds the modules `lite6_facts`, `lite6_settings` and
`lite6_recipe`, each a thin layer over the Python API (`import lite6cli`). Ansible finds the
collection through ANSIBLE_COLLECTIONS_PATH: `python -m lite6cli.ansible` prints the folder.
"""

from __future__ import annotations

import os

COLLECTIONS_PATH = os.path.dirname(os.path.abspath(__file__))  # holds ansible_collections/
