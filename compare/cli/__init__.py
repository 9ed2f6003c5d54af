"""The command line: arguments, running a case or a study, writing its outputs, signals and exit codes."""
