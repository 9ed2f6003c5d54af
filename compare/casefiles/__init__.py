"""The case files: YAML 1.2 loading, the schema, the ``robot:`` and ``machine:`` blocks, limits, bundled cases."""
