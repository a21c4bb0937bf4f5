"""Role colours (RGB, 0-1), the one list for the robots' own rviz markers (the controller) and
the team monitor's: index = rank, 0 = leader; grey for a robot without a role."""

ROLE_COLOURS = [(1.0, 0.8, 0.0), (0.1, 0.6, 1.0), (0.2, 0.8, 0.3), (0.8, 0.3, 0.9),
                (1.0, 0.4, 0.3), (0.3, 0.9, 0.9)]
NO_ROLE_COLOUR = (0.5, 0.5, 0.5)     # standby robots


def role_colour(role):
    """The colour of a role, grey for no role (-1)."""
    return ROLE_COLOURS[role % len(ROLE_COLOURS)] if role >= 0 else NO_ROLE_COLOUR
