#include <cstdio>
int main() { std::puts("teleop-master"); return 0; }
