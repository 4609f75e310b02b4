"""Co-simulation tools for the mixing adaptive controller FMUs: the SSP reader shared by every
master, the fmpy master, the libcosim runner, plots and the command line."""

class UserError(Exception):
    """A problem with what the user asked for: reported as one line, exit status 2."""
