"""icedem-render: pictures and a movie of an icedem run from its snapshots
(docs/output-format.md): ParaView (pvpython on a private Xvfb) where installed,
matplotlib otherwise. Usage: tools/README.md."""
