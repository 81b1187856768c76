# zhestd in a Debian 12 image. The build stage runs the same Makefile
# targets as a developer machine; the runtime stage has only the shared
# libraries, the binary, the page (with its vendored decoder) and the schema.
FROM debian:12 AS build
RUN apt-get update -qq && apt-get install -y -qq make && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY Makefile ./
RUN make deps-build
COPY server ./server
RUN make build/zhestd
# The page's meshopt decoder comes from the meshoptimizer npm package.
COPY tests/package.json tests/package-lock.json ./tests/
RUN make web/vendor/meshopt_decoder.mjs

FROM debian:12
RUN apt-get update -qq \
 && apt-get install -y -qq --no-install-recommends libmicrohttpd12 libjansson4 libsqlite3-0 zlib1g libssl3 libexpat1 \
    libhunspell-1.7-0 hunspell-uk libmeshoptimizer2d libjpeg62-turbo \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --home-dir /var/lib/zhest --create-home zhest
COPY --from=build /src/build/zhestd /usr/local/bin/zhestd
COPY web /usr/share/zhest/web
COPY --from=build /src/web/vendor /usr/share/zhest/web/vendor
COPY schema /usr/share/zhest/schema
USER zhest
VOLUME /var/lib/zhest
EXPOSE 8080
CMD ["zhestd", "--bind", "0.0.0.0", "--port", "8080", "--db", "/var/lib/zhest/zhest.db", \
     "--web", "/usr/share/zhest/web", "--schema", "/usr/share/zhest/schema"]
