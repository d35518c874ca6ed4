"""`python -m lite6cli.ansible`: the folder to put in ANSIBLE_COLLECTIONS_PATH."""

from . import COLLECTIONS_PATH

print(COLLECTIONS_PATH)
