"""Hindsight Studio: a local web app to write a mission, see it fail or win, and play it."""
