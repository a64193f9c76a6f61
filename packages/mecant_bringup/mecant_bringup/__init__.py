"""Bring-up of the MECANT I graph: in-process launch, closed-loop runs, joystick, recording."""
