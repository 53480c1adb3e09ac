# The ODE simulator lands with issue 4.
