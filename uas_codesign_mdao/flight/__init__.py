"""Flight core (flat trajectory optimization); pure numpy/CasADi, no OpenMDAO."""
