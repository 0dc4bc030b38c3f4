# Placeholder: the DDS foundation generates the types here (fastddsgen -cs at build time).
