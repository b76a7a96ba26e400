"""friwalk-verify: machine-checked analysis of the FriWalk bang-bang path follower."""
__version__ = "0.1.0"
