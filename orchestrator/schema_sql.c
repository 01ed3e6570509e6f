/* schema_sql.c: the schema files of schema/ embedded in the binary, so that sweep needs nothing at run time
 * to create or migrate a database. The bytes are the files themselves (assembler .incbin, path relative to
 * the repository root where make runs), so there is no second copy to drift; tests/orch/test_schema.sh
 * checks that `sweep schema` prints exactly the files schema/NNN-name.sql. A new migration is a new file here
 * and a new line in db.c's table. */
#include "schema_sql.h"

__asm__(".section .rodata\n"
        ".global sweep_schema_001\n"
        ".type sweep_schema_001, @object\n"
        "sweep_schema_001:\n"
        ".incbin \"schema/001-core.sql\"\n"
        ".byte 0\n"
        ".global sweep_schema_002\n"
        ".type sweep_schema_002, @object\n"
        "sweep_schema_002:\n"
        ".incbin \"schema/002-results.sql\"\n"
        ".byte 0\n"
        ".previous\n");
