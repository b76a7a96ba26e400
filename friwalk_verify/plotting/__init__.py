"""Plots take a result object and an optional ``ax`` and return the handles; no computation."""
