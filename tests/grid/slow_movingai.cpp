// Every scenario line of every MovingAI map: the length equals the optimum.
#include "movingai_check.hpp"

TEST(MovingAi, EveryLengthIsOptimal) { sitenav::test::checkMovingAiLengths(1); }
