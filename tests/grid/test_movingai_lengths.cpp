// Every 20th MovingAI scenario (the full set is in slow_movingai.cpp).
#include "movingai_check.hpp"

TEST(MovingAi, EveryTwentiethLengthIsOptimal) { sitenav::test::checkMovingAiLengths(20); }
