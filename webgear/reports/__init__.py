"""Design reports and figures (matplotlib). Nothing imports ``reports`` except the CLI."""
