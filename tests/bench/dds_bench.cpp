// Filled in shortly: round trip of each topic through the wrappers vs bare Fast DDS.
int main() { return 0; }
