"""Model assembly: DOF map, parts, placement of webs and segments, supports, variants."""
