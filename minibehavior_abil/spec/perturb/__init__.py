"""Knowledge-base perturbations: kinds as data (``kinds``), generic edits (``operations``), seeded draws (``apply``)."""
