"""What a run writes, whatever the study: tables, JSON, figures, the deformed machine, VTK field data, progress bars, and the ``--out`` transaction with the signals that must not break it."""
