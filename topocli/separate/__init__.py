"""Chapter 6: two robots carrying a cable into a configuration that separates red objects from
blue ones (separating configurations, joint / decoupled / sequential planners, cable tightening,
independent verification). Pure algorithms: no file I/O here."""
