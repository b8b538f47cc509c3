"""virbot-tui: offline programming for the Scorbot ER-4PC in the terminal."""

__version__ = "0.1.0"
