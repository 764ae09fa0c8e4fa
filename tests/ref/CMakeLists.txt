# Stage tests of the CPU reference pipeline (label unit: no GL).
