"""The server's routes, one router per concern.

- :mod:`~fuzzypass.web.routers.pages`: ``/`` (the page) and ``/docs`` (the API docs).
- :mod:`~fuzzypass.web.routers.planning`: ``/api/health``, ``/api/model``, ``/api/random``,
  ``/api/plan``, ``/api/pass``, ``/api/grade_map``, ``/api/simulate``, ``/api/scenario/validate``.
- :mod:`~fuzzypass.web.routers.systems`: ``/api/system`` and its ``choose``, ``upload`` and
  ``download``.

Routes reach the server's state through ``request.app.state``: ``model`` (the
pass model) and ``sessions`` (:class:`~fuzzypass.web.sessions.Sessions`).
"""
