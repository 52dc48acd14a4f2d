"""icedem-render: pictures and a movie of an icedem run from its snapshots
(docs/output-format.md): ParaView (pvpython under xvfb-run) where installed,
matplotlib otherwise. Usage: tools/README.md."""
