// granlabd's OpenAPI document through an external OpenAPI 3.0 validator (swagger-parser, as
// client generators read it): a schema keyword 3.0 lacks (propertyNames, say) fails here.
//   node tests/openapi/validate_openapi.js server/daemon/http/openapi.json
// Its dependency comes from deploy/install-deps.sh (npm ci in tests/openapi).
let SwaggerParser;
try {
  SwaggerParser = require("@apidevtools/swagger-parser");
} catch (e) {
  console.error("validate_openapi: @apidevtools/swagger-parser is not installed in tests/openapi: " +
                "run deploy/install-deps.sh (npm ci --prefix tests/openapi)");
  process.exit(2);
}
const file = process.argv[2];
SwaggerParser.validate(file)
  .then(api => console.log(`${file}: valid OpenAPI ${api.openapi} (${Object.keys(api.paths).length} paths)`))
  .catch(err => { console.error(`${file}: ${err.message}`); process.exit(1); });
