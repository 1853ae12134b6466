"""The design method's measures of a hand (design-method.md section 5).

:mod:`~mjhand.metrics.kapandji` runs the Kapandji test and
:mod:`~mjhand.metrics.kapandji_results` holds what it reports. The contact IK
(:mod:`~mjhand.metrics.ik`, its mink tasks and limits in :mod:`~mjhand.metrics.ik_tasks`)
brings the thumb's pulp onto each finger target (:mod:`~mjhand.metrics.targets`: sites and
joint creases), starting from the sampled poses nearest it (:mod:`~mjhand.metrics.seeds`).
:mod:`~mjhand.metrics.opposability` measures the Thumb Opposability Index, on the grid
volumes of :mod:`~mjhand.metrics.cells`.

Import the names from their modules: each pulls in only what it needs (the contact IK alone
loads mink).
"""
