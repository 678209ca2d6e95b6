LOAD SILENT <http://example.org/data.ttl> INTO GRAPH <http://example.org/g> ;
LOAD <http://example.org/data2.ttl> ;
CLEAR SILENT DEFAULT ; CLEAR NAMED ; DROP ALL ; DROP GRAPH <http://example.org/g> ;
CREATE SILENT GRAPH <http://example.org/new> ;
ADD DEFAULT TO GRAPH <http://example.org/g> ; MOVE SILENT <http://example.org/g> TO DEFAULT ;
COPY <http://example.org/a> TO <http://example.org/b> ;
