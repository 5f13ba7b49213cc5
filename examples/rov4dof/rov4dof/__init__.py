"""A 4-DOF ROV model for fdi-drake, kept in a package of its own (``rov4dof.model``)."""
