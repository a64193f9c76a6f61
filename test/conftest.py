"""The project's tests use the public harness (mecant_bringup.testing) through the ``mecant``
pytest plugin that the package registers; nothing of their own is needed here."""
