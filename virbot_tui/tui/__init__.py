"""The Textual app. Importing this package imports Textual; the headless commands never do."""
