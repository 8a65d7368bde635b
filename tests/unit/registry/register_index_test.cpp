// RegisterIndex (register_index.hpp) against the model it indexes: at every address the
// register ServoModel::at finds, with find_unit's unit and physical_value's arithmetic.
#include "arm/registry/register_index.hpp"

#include <gtest/gtest.h>

#include "arm/registry/registry.hpp"

using namespace arm::registry;

TEST(RegisterIndex, EveryAddressOfEveryModelAsTheModelSays) {
    for (const ServoModel& m : servo_models()) {
        const RegisterIndex index(m);
        EXPECT_EQ(&index.model(), &m);
        // Past the table's end too, and an address no uint16_t holds.
        for (uint32_t a = 0; a < uint32_t(m.table_size()) + 8; ++a) {
            const Register* r = m.at(uint16_t(a));
            const RegisterIndex::Entry* e = index.at(a);
            ASSERT_EQ(e ? e->reg : nullptr, r) << m.name << " address " << a;
            if (!r) continue;
            EXPECT_EQ(e->unit, find_unit(r->unit)) << m.name << " " << r->name;
            for (int64_t v : {r->min, r->max, int64_t{0}, int64_t{1}, (r->min + r->max) / 2})
                EXPECT_EQ(e->physical(v), physical_value(m, *r, v)) << m.name << " " << r->name << " " << v;
        }
        EXPECT_EQ(index.at(0x10000), nullptr);
    }
}

TEST(RegisterIndex, HandWorkedXm430) {
    // XM430-W350 (e-manual): present_position at 132, 4 bytes, 0.088 deg per unit, so 2048 is
    // 180.224 deg; present_current at 126 in 2.69 mA; 133 is inside present_position, no start.
    const ServoModel* m = find_servo("XM430-W350");
    ASSERT_TRUE(m);
    const RegisterIndex index(*m);
    const auto* e = index.at(132);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->reg->name, "present_position");
    EXPECT_EQ(e->unit->symbol, "deg");
    EXPECT_DOUBLE_EQ(*e->physical(2048), 180.224);
    ASSERT_TRUE(index.at(126));
    EXPECT_DOUBLE_EQ(*index.at(126)->physical(100), 269.0);
    EXPECT_EQ(index.at(133), nullptr);
    // id (7) is in unit none: no factor, no physical value.
    ASSERT_TRUE(index.at(7));
    EXPECT_FALSE(index.at(7)->physical(1));
}
