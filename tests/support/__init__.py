"""Reusable test helpers: a fake OpenAI-compatible HTTP server and tiny images."""
