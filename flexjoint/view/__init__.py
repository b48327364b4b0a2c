"""The view machinery: how the course draws, independent of any one lesson.

Colours and line styles (:mod:`.style`), described matplotlib charts
(:mod:`.chart`), the browser-drawn live view with its JavaScript, CSS and the
vendored chart library (:mod:`.live`, ``live.js``, ``live.css``, ``vendor/``),
the slider-panel machinery every lesson's panel is built with (:mod:`.panel`)
and the coloured check line of the exercise sheets (:mod:`.verdict`).

May import: :mod:`flexjoint.core`, matplotlib, anywidget, traitlets,
ipywidgets and IPython (the heavy ones lazily or only in these modules) --
nothing from the lessons, the exercises or grading. No lesson's content lives
here: a chart class never knows which lesson draws it.
"""
