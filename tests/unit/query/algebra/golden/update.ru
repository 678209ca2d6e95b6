PREFIX ex: <http://example.org/>
INSERT DATA { ex:a ex:b "c" . GRAPH ex:g { ex:a ex:b _:n } } ;
DELETE DATA { ex:a ex:b "c" } ;
DELETE WHERE { ?a ex:b ?c . GRAPH ?g { ?a ex:d ?c } } ;
WITH ex:g DELETE { ?a ex:b ?c } INSERT { ?a ex:b [ ex:was ?c ] } USING ex:u USING NAMED ex:n WHERE { ?a ex:b ?c } ;
INSERT { GRAPH ex:h { ?s ?p ?o } } WHERE { ?s ?p ?o OPTIONAL { ?o ?p ?s } }
