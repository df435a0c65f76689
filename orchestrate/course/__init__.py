"""The course: the reference study's experiments, built on the engine of :mod:`orchestrate`.

=====================  ==========================================================
``scenarios``          the study's experiments as cases and figures (``orchestrate run``)
``studies``            the studies the generic engines run: ride and comfort, the
                       sweep studies, the SSP cross-check, signal colours
``analysis``           the linear-system analysis and the report's errata (``orchestrate analyze``)
``explore``            the interactive explorer and animations (``orchestrate explore``)
=====================  ==========================================================

Nothing in the engine imports the course, except the command line, which offers it.
"""
