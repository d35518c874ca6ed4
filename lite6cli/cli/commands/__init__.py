"""One module per verb; each exposes `command`, loaded only when used."""
