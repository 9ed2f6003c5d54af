"""What a run writes, whatever the study: tables, JSON, figures, the deformed machine, the ``--out`` transaction, progress bars."""
