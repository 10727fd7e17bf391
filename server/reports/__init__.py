"""Progress reports for therapists: statistics, charts, ABA data-sheet exports, erasure.

``stats`` reads the store, ``charts`` draws SVG from the statistics, ``export`` writes CSV and
JSON documents, ``erasure`` deletes a child and everything held about them.
"""
