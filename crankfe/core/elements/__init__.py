"""Element formulations: Timoshenko beams, 20-node bricks, interfaces, ties, cut cells."""
