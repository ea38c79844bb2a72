"""Run-time plumbing: worker processes, orphan guards, progress reporting, atomic files."""
