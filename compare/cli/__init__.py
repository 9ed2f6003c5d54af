"""The command line: arguments, running a case or a study, writing its outputs, messages and exit codes."""
