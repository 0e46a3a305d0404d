"""Evaluation: how well a run did, and its outputs.

- ``metrics``: the paper's navigation metrics of one episode, defined exactly;
- ``detection_score``: the people perception against the simulator's truth;
- ``episode_outputs``: one episode's metrics.json and pictures, written to a folder;
- ``control_scenarios``: the controller's closed-loop scenarios on known outlines.

The simulator and the runner that produce the episodes are ``memnav.sim``; the pictures
``memnav.viz``.
"""
