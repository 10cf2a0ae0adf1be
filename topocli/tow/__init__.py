"""Chapter 5: towing a payload with ground robots (quasi-static, dry friction) and carrying one
with aerial robots (direct / inverse problem, uniqueness, stability).

Pure algorithms over plain data and pydantic models; no file I/O, printing or plotting here.
"""
