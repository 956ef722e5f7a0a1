# sources of engine/dynamics
