"""Dynamics: modes, FRFs, load cases, gas loads, Campbell, response quantities."""
